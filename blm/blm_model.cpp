#include "blm/blm_model.hpp"

#include "blm/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace flexgrip::blm {

std::vector<std::string> object_param_names(int circles, bool reference_point) {
  std::vector<std::string> names;
  if (reference_point) names = {"x_o", "y_o"};
  for (int c = 1; c <= circles; ++c) {
    names.push_back("x_" + std::to_string(c));
    names.push_back("y_" + std::to_string(c));
  }
  return names;
}

namespace {
std::string name_or(const std::vector<std::string>& names, int i, const std::string& fallback) {
  return i >= 0 && i < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(i)] : fallback;
}
}  // namespace

std::string BlmModel::contact_name(int i) const { return name_or(contact_names, i, "f" + std::to_string(i + 1)); }

std::string BlmModel::param_name(int j) const {
  if (j < static_cast<int>(param_names.size())) return param_names[static_cast<std::size_t>(j)];
  if (j == 0) return "x_o";
  if (j == 1) return "y_o";
  return (j % 2 == 0 ? "x_" : "y_") + std::to_string(j / 2);
}

std::string BlmModel::input_name(int k) const {
  if (k < static_cast<int>(input_names.size())) return input_names[static_cast<std::size_t>(k)];
  if (k == 0) return "f_e,x";
  if (k == 1) return "f_e,y";
  return input_count() == 3 ? std::string("f_a") : "f_a" + std::to_string(k - 1);
}

std::string BlmModel::sensor_name(int r) const { return name_or(sensor_names, r, "z" + std::to_string(r + 1)); }

ForceVector BlmModel::contact_forces(const ParamVector& x, const InputVector& u) const {
  const InputVector du = u - u_bar;
  return f_bar + force_jacobian(du(actuator)) * (x - x_bar) + L_f * du;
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

std::string shape(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "×" + std::to_string(c); }

void require_shape(const std::string& field, const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const std::string& why) {
  if (m.rows() != rows || m.cols() != cols)
    throw InputError(field, shape(m.rows(), m.cols()), "expected " + shape(rows, cols) + " (" + why + ")");
}

void require_names(const std::string& field, const std::vector<std::string>& names, int count) {
  if (names.empty()) return;
  if (static_cast<int>(names.size()) != count)
    throw InputError(field, std::to_string(names.size()) + " names", "expected " + std::to_string(count) + " or none");
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (n.empty()) throw InputError(field, "an empty name", "every name must be non-empty");
    if (!seen.insert(n).second) throw InputError(field, "\"" + n + "\"", "names must be unique");
  }
}
}  // namespace

void BlmModel::validate() const {
  const Eigen::Index nx = x_bar.size(), nc = f_bar.size(), nu = u_bar.size(), ns = s_bar.size();
  if (nx < 2) throw InputError("x_bar", std::to_string(nx) + " values", "expected at least 2 object parameters");
  if (nc < 1) throw InputError("f_bar", "empty", "expected at least one contact");
  if (nu < 3) throw InputError("u_bar", std::to_string(nu) + " values", "expected (f_ex, f_ey) and at least one actuator force");
  if (actuator < 2 || actuator >= nu)
    throw InputError("actuator", std::to_string(actuator), "expected an actuator input, 2.." + std::to_string(nu - 1));
  if (ns == 0) throw InputError("s_bar", "empty", "expected at least one sensor");
  require_shape("J_f", J_f, nc, nx, "contacts × parameters");
  require_shape("H_f", H_f, nc, nx, "contacts × parameters");
  require_shape("L_f", L_f, nc, nu, "contacts × inputs");
  if (J_z.rows() != ns)
    throw InputError("J_s", std::to_string(J_z.rows()) + " rows", "expected one row per sensor (" + std::to_string(ns) + ")");
  if (J_z.cols() != nx)
    throw InputError("J_s", std::to_string(J_z.cols()) + " columns", "expected " + std::to_string(nx) + " (one per object parameter)");
  require_names("contact_names", contact_names, static_cast<int>(nc));
  require_names("param_names", param_names, static_cast<int>(nx));
  require_names("input_names", input_names, static_cast<int>(nu));
  require_names("sensor_names", sensor_names, static_cast<int>(ns));
  require_finite("x_bar", x_bar);
  require_finite("u_bar", u_bar);
  require_finite("f_bar", f_bar);
  require_finite("J_f", J_f);
  require_finite("H_f", H_f);
  require_finite("L_f", L_f);
  require_finite("s_bar", s_bar);
  require_finite("J_s", J_z);
}

namespace {
void require_pairing(const std::string& field, const std::vector<int>& partner) {
  const int n = static_cast<int>(partner.size());
  for (int i = 0; i < n; ++i) {
    const int p = partner[static_cast<std::size_t>(i)];
    if (p < 0 || p >= n || partner[static_cast<std::size_t>(p)] != i)
      throw InputError(field + "[" + std::to_string(i) + "]", std::to_string(p),
                       "mirror partners must pair up: partner[partner[i]] = i, each in 0.." + std::to_string(n - 1));
  }
}

const std::vector<int> thesis_partner{2, 3, 0, 1, 4};  // 1↔3, 2↔4, 5 fixed
}  // namespace

ParamMatrix mirror_params(const std::vector<int>& circle_partner, bool reference_point) {
  require_pairing("circle_partner", circle_partner);
  const int n = static_cast<int>(circle_partner.size());
  const int first = reference_point ? 2 : 0;
  ParamMatrix m = ParamMatrix::Zero(first + 2 * n, first + 2 * n);
  if (reference_point) {
    m(0, 0) = -1.0;  // x_o
    m(1, 1) = 1.0;   // y_o
  }
  for (int c = 0; c < n; ++c) {
    const int p = circle_partner[static_cast<std::size_t>(c)];
    m(first + 2 * c, first + 2 * p) = -1.0;
    m(first + 1 + 2 * c, first + 1 + 2 * p) = 1.0;
  }
  return m;
}

ParamMatrix mirror_params() { return mirror_params(thesis_partner); }

ForceMatrix mirror_contacts(const std::vector<int>& contact_partner) {
  require_pairing("contact_partner", contact_partner);
  const auto n = static_cast<Eigen::Index>(contact_partner.size());
  ForceMatrix m = ForceMatrix::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) m(i, contact_partner[static_cast<std::size_t>(i)]) = 1.0;
  return m;
}

ForceMatrix mirror_contacts() { return mirror_contacts(thesis_partner); }

}  // namespace flexgrip::blm
