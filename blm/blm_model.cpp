#include "blm/blm_model.hpp"

#include "blm/input_error.hpp"

#include <cmath>
#include <string>

namespace flexgrip::blm {

ForceVector BlmModel::contact_forces(const ParamVector& x, const InputVector& u) const {
  const InputVector du = u - u_bar;
  const double dfa = du(static_cast<int>(Input::actuator));
  return f_bar + force_jacobian(dfa) * (x - x_bar) + L_f * du;
}

Eigen::VectorXd BlmModel::sensor_readings(const ParamVector& x) const { return s_bar + J_z * (x - x_bar); }

namespace {
void require_finite(const std::string& field, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!std::isfinite(m(i, j)))
        throw InputError(field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", number(m(i, j)),
                         "every entry must be a finite number");
}
}  // namespace

void BlmModel::validate() const {
  if (J_z.rows() != s_bar.size())
    throw InputError("J_s", std::to_string(J_z.rows()) + " rows", "expected one row per sensor (" + std::to_string(s_bar.size()) + ")");
  if (J_z.cols() != n_params)
    throw InputError("J_s", std::to_string(J_z.cols()) + " columns",
                     "expected " + std::to_string(n_params) + " (one per object parameter)");
  if (s_bar.size() == 0) throw InputError("s_bar", "empty", "expected at least one sensor");
  require_finite("x_bar", x_bar);
  require_finite("u_bar", u_bar);
  require_finite("f_bar", f_bar);
  require_finite("J_f", J_f);
  require_finite("H_f", H_f);
  require_finite("L_f", L_f);
  require_finite("s_bar", s_bar);
  require_finite("J_s", J_z);
}

ParamMatrix mirror_params() {
  ParamMatrix m = ParamMatrix::Zero();
  m(0, 0) = -1.0;  // x_o
  m(1, 1) = 1.0;   // y_o
  // circles: 1↔3, 2↔4, 5 fixed; x negated, y kept
  const int partner[5] = {2, 3, 0, 1, 4};
  for (int c = 0; c < 5; ++c) {
    const int p = partner[c];
    m(2 + 2 * c, 2 + 2 * p) = -1.0;
    m(3 + 2 * c, 3 + 2 * p) = 1.0;
  }
  return m;
}

ForceMatrix mirror_contacts() {
  ForceMatrix m = ForceMatrix::Zero();
  m(0, 2) = m(2, 0) = 1.0;
  m(1, 3) = m(3, 1) = 1.0;
  m(4, 4) = 1.0;
  return m;
}

}  // namespace flexgrip::blm
