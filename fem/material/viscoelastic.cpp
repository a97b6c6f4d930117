#include "fem/material/viscoelastic.hpp"

#include <cmath>

namespace flexgrip::fem {

double prony_step_factor(double x) { return x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x; }

template <int Dim>
PronyHistory<Dim>::PronyHistory(PronySeries series, std::size_t points)
    : series_(std::move(series)),
      base_(points, Stress::Zero()),
      internal_(series_.times.size(), std::vector<Stress>(points, Stress::Zero())) {}

template <int Dim>
std::vector<ViscousTerm<Dim>> PronyHistory<Dim>::step_terms(double dt) const {
  std::vector<ViscousTerm<Dim>> terms(base_.size());
  double scale = series_.long_term();
  for (std::size_t i = 0; i < series_.times.size(); ++i) scale += series_.weights[i] * prony_step_factor(dt / series_.times[i]);
  for (std::size_t p = 0; p < base_.size(); ++p) terms[p].scale = scale;
  for (std::size_t i = 0; i < series_.times.size(); ++i) {
    const double x = dt / series_.times[i];
    const double decay = std::exp(-x), gamma = series_.weights[i] * prony_step_factor(x);
    for (std::size_t p = 0; p < base_.size(); ++p) terms[p].history += decay * internal_[i][p] - gamma * base_[p];
  }
  return terms;
}

template <int Dim>
void PronyHistory<Dim>::commit(double dt, const std::vector<Stress>& base_stress) {
  for (std::size_t i = 0; i < series_.times.size(); ++i) {
    const double x = dt / series_.times[i];
    const double decay = std::exp(-x), gamma = series_.weights[i] * prony_step_factor(x);
    for (std::size_t p = 0; p < base_.size(); ++p) internal_[i][p] = decay * internal_[i][p] + gamma * (base_stress[p] - base_[p]);
  }
  base_ = base_stress;
}

template class PronyHistory<2>;
template class PronyHistory<3>;

}  // namespace flexgrip::fem
