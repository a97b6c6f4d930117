#include "reduction/blm_validation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace flexgrip::reduction {

BlmComparison compare_blm_with_prbm(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal,
                                    const ComparisonOptions& o) {
  BlmComparison out;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> actuator(o.actuator_min, o.actuator_max);
  const int nc = model.contact_count();
  std::vector<std::vector<double>> lin(static_cast<std::size_t>(nc)), bil(static_cast<std::size_t>(nc));
  out.errors.assign(static_cast<std::size_t>(nc), ContactErrors{});
  for (int k = 0; k < o.samples; ++k) {
    ComparisonSample s;
    s.x.resize(model.param_count());
    for (int i = 0; i < model.param_count(); ++i)
      s.x(i) = model.x_bar(i) + (o.sigmas.empty() ? o.sigma : o.sigmas.at(static_cast<std::size_t>(i))) * normal(rng);
    s.u = model.u_bar;
    s.u(model.actuator) = actuator(rng);
    const Equilibrium e = solve_equilibrium(m, s.x, s.u, &nominal, &model.x_bar, &model.u_bar);
    s.converged = e.converged;
    const blm::ParamVector dx = s.x - model.x_bar;
    const blm::InputVector du = s.u - model.u_bar;
    s.linear = model.f_bar + model.J_f * dx + model.L_f * du;
    s.bilinear = model.contact_forces(s.x, s.u);
    s.prbm = blm::ForceVector::Zero(nc);
    if (!e.converged) {
      ++out.failed;
      out.samples.push_back(s);
      continue;
    }
    s.prbm = e.contact_forces;
    s.all_contacts = std::all_of(e.in_contact.begin(), e.in_contact.end(), [](bool c) { return c; });
    if (s.all_contacts) {
      ++out.kept_all;
      for (int c = 0; c < nc; ++c) {
        auto& st = out.errors[static_cast<std::size_t>(c)];
        lin[static_cast<std::size_t>(c)].push_back(std::abs(s.prbm(c) - s.linear(c)) / model.f_bar(c));
        bil[static_cast<std::size_t>(c)].push_back(std::abs(s.prbm(c) - s.bilinear(c)) / model.f_bar(c));
        st.max_bilinear_abs = std::max(st.max_bilinear_abs, std::abs(s.prbm(c) - s.bilinear(c)));
      }
    } else {
      ++out.lost_contact;
    }
    out.samples.push_back(s);
  }
  auto summarise = [](std::vector<double>& e, double& mean, double& p90, double& max) {
    if (e.empty()) return;
    std::sort(e.begin(), e.end());
    double sum = 0.0;
    for (double v : e) sum += v;
    mean = sum / static_cast<double>(e.size());
    p90 = e[static_cast<std::size_t>(0.9 * static_cast<double>(e.size() - 1))];
    max = e.back();
  };
  for (std::size_t c = 0; c < out.errors.size(); ++c) {
    auto& st = out.errors[c];
    summarise(lin[c], st.mean_linear, st.p90_linear, st.max_linear);
    summarise(bil[c], st.mean_bilinear, st.p90_bilinear, st.max_bilinear);
  }
  return out;
}

}  // namespace flexgrip::reduction
