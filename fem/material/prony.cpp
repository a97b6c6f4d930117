#include "fem/material/prony.hpp"
#include "errors/errors.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexgrip::fem {

double PronySeries::long_term() const {
  double s = 0.0;
  for (double w : weights) s += w;
  return 1.0 - s;
}

double PronySeries::relaxation(double t) const {
  double g = long_term();
  for (std::size_t i = 0; i < times.size(); ++i) g += weights[i] * std::exp(-t / times[i]);
  return g;
}

void PronySeries::validate(const std::string& field) const {
  if (times.size() != weights.size())
    throw flexgrip::InputError(
        fmt::format("{}: {} times and {} weights are not valid; give one weight per time", field, times.size(), weights.size()));
  double sum = 0.0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!(times[i] > 0.0) || !std::isfinite(times[i]))
      throw flexgrip::InputError(fmt::format("{}.times[{}]: {:g} s is not valid; relaxation times must be > 0 s", field, i, times[i]));
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
      throw flexgrip::InputError(fmt::format("{}.weights[{}]: {:g} is not valid; weights must be >= 0", field, i, weights[i]));
    sum += weights[i];
  }
  if (!(sum < 1.0))
    throw flexgrip::InputError(
        fmt::format("{}.weights: they sum to {:g}, which is not valid; the sum must be below 1 (the long-term "
                    "stiffness 1 − Σ g_i must stay positive)",
                    field, sum));
}

PronySeries assumed_pa2200_series() { return {{1.0, 10.0, 100.0, 1e3, 1e4}, {0.05, 0.05, 0.06, 0.07, 0.09}}; }

namespace {
/// Lawson–Hanson non-negative least squares: min ‖Ax − b‖ subject to x ≥ 0.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * A.norm() * b.norm();
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w(j) > tol && (best < 0 || w(j) > w(best))) best = j;
    if (best < 0) break;
    passive[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      std::vector<Eigen::Index> P;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)]) P.push_back(j);
      Eigen::MatrixXd AP(A.rows(), static_cast<Eigen::Index>(P.size()));
      for (std::size_t k = 0; k < P.size(); ++k) AP.col(static_cast<Eigen::Index>(k)) = A.col(P[k]);
      const Eigen::VectorXd zP = AP.colPivHouseholderQr().solve(b);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      for (std::size_t k = 0; k < P.size(); ++k) z(P[k]) = zP(static_cast<Eigen::Index>(k));
      bool feasible = true;
      for (Eigen::Index j : P) feasible = feasible && z(j) > 0.0;
      if (feasible) {
        x = z;
        break;
      }
      double alpha = 1.0;
      for (Eigen::Index j : P)
        if (z(j) <= 0.0) alpha = std::min(alpha, x(j) / (x(j) - z(j)));
      x += alpha * (z - x);
      for (Eigen::Index j : P)
        if (x(j) <= 1e-15) {
          x(j) = 0.0;
          passive[static_cast<std::size_t>(j)] = false;
        }
    }
  }
  return x;
}
}  // namespace

namespace {

/// Rejects data that is not a curve of increasing times > 0 and values > 0 that falls
/// (relaxation) or rises (creep), allowing noise of 2 % of its span against the trend.
void check_curve(const std::vector<double>& t, const std::vector<double>& v, int per_decade, bool rising) {
  const char* kind = rising ? "creep" : "relaxation";
  if (t.size() != v.size()) throw flexgrip::InputError(fmt::format("{} data: times and values differ in length", kind));
  if (t.size() < 3) throw flexgrip::InputError(fmt::format("{} data: {} points are not enough; expected at least 3", kind, t.size()));
  if (per_decade < 1 || per_decade > 4) throw flexgrip::InputError("per_decade", std::to_string(per_decade), "expected 1..4");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(t[k] > 0.0) || !std::isfinite(t[k]))
      throw flexgrip::InputError(fmt::format("{} data row {}: time {:g} s is not valid; times must be > 0 s", kind, k + 1, t[k]));
    if (k > 0 && !(t[k] > t[k - 1]))
      throw flexgrip::InputError(
          fmt::format("{} data row {}: time {:g} s does not increase (previous {:g} s); times must increase", kind, k + 1, t[k], t[k - 1]));
    if (!(v[k] > 0.0) || !std::isfinite(v[k]))
      throw flexgrip::InputError(fmt::format("{} data row {}: value {:g} is not valid; a {} must be > 0", kind, k + 1, v[k],
                                             rising ? "creep compliance" : "relaxation modulus"));
    // no measurement in any unit is beyond 1e±100; 1/J0 of a creep fit stays finite
    if (!(v[k] >= 1e-100 && v[k] <= 1e100))
      throw flexgrip::InputError(
          fmt::format("{} data row {}: value {:g} is not valid; expected 1e-100..1e100 in the data's unit", kind, k + 1, v[k]));
  }
  // each decade is a term of the fit; 16 decades (1 µs to 3 years, say) is more than any test
  if (const double decades = std::log10(t.back() / t.front()); !(decades <= 16.0))
    throw flexgrip::InputError(
        fmt::format("{} data: times {:g} s to {:g} s span {:.3g} decades; expected at most 16", kind, t.front(), t.back(), decades));
  const double span = *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  const double sign = rising ? -1.0 : 1.0;  // compare −v for creep: it must not fall
  double extreme = sign * v.front();
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (sign * v[k] > extreme + 0.02 * span + 1e-12 * std::abs(extreme))
      throw flexgrip::InputError(
          rising ? fmt::format("creep data row {}: value {:g} falls below the earlier {:g}; a creep curve must not decrease (is this "
                               "relaxation data?)",
                               k + 1, v[k], sign * extreme)
                 : fmt::format("relaxation data row {}: value {:g} rises above the earlier {:g}; a relaxation curve must not increase "
                               "(is this creep data?)",
                               k + 1, v[k], sign * extreme));
    extreme = std::min(extreme, sign * v[k]);
  }
}

/// Log-spaced times, `per_decade` per decade, covering the data's span in whole decades.
std::vector<double> time_grid(const std::vector<double>& t, int per_decade) {
  const double d0 = std::floor(std::log10(t.front())), d1 = std::ceil(std::log10(t.back()));
  std::vector<double> tau;
  for (double d = d0; d <= d1 + 1e-9; d += 1.0 / per_decade) tau.push_back(std::pow(10.0, d));
  return tau;
}

}  // namespace

namespace {

/// NNLS fit of v(t) ≈ c0 + Σ c_i φ(t/τ_i) over the grid τ, with φ(x) = e^{−x} (relaxation) or
/// 1 − e^{−x} (creep); the residual's RMS and maximum in the data's unit.
struct BasisFit {
  Eigen::VectorXd c;
  double rms = 0.0, max = 0.0;
};

BasisFit fit_basis(const std::vector<double>& t, const std::vector<double>& v, const std::vector<double>& tau, bool creep) {
  const auto m = static_cast<Eigen::Index>(t.size()), n = static_cast<Eigen::Index>(tau.size()) + 1;
  Eigen::MatrixXd A(m, n);
  Eigen::VectorXd b(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    A(k, 0) = 1.0;
    for (Eigen::Index i = 1; i < n; ++i) {
      const double x = t[static_cast<std::size_t>(k)] / tau[static_cast<std::size_t>(i - 1)];
      A(k, i) = creep ? -std::expm1(-x) : std::exp(-x);
    }
    b(k) = v[static_cast<std::size_t>(k)];
  }
  // fitted in units of the largest value, so that no square overflows or underflows
  const double scale = b.cwiseAbs().maxCoeff();
  b /= scale;
  BasisFit f;
  f.c = scale * nnls(A, b);
  const Eigen::VectorXd r = A * f.c / scale - b;
  f.rms = scale * std::sqrt(r.squaredNorm() / static_cast<double>(m));
  f.max = scale * r.cwiseAbs().maxCoeff();
  return f;
}

}  // namespace

PronyFit fit_relaxation(const std::vector<double>& t, const std::vector<double>& E, int per_decade) {
  check_curve(t, E, per_decade, false);
  const std::vector<double> tau = time_grid(t, per_decade);
  const BasisFit b = fit_basis(t, E, tau, false);
  PronyFit f;
  f.instantaneous = b.c.sum();
  for (std::size_t i = 0; i < tau.size(); ++i)
    if (const double ci = b.c(static_cast<Eigen::Index>(i) + 1); ci > 1e-12 * f.instantaneous) {
      f.series.times.push_back(tau[i]);
      f.series.weights.push_back(ci / f.instantaneous);
    }
  f.rms_residual = b.rms;
  f.max_residual = b.max;
  return f;
}

PronySeries relaxation_from_creep(double J0, const std::vector<double>& lambda, const std::vector<double>& Jk, double& E0) {
  // s·J̄(s) = J0 + Σ J_k a_k/(s + a_k), a_k = 1/λ_k; its zeros z_i (one left of each pole −a_k,
  // interlacing) are the poles of s·Ē(s) = 1/(s·J̄(s)): τ_i = −1/z_i, E_i = 1/(z_i (sJ̄)'(z_i)).
  std::vector<double> a;
  std::vector<double> w;
  for (std::size_t k = 0; k < lambda.size(); ++k)
    if (Jk[k] > 0.0) a.push_back(1.0 / lambda[k]), w.push_back(Jk[k]);
  std::vector<std::size_t> order(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return a[i] < a[j]; });
  const auto f = [&](double s) {
    double v = J0;
    for (std::size_t k = 0; k < a.size(); ++k) v += w[k] * a[k] / (s + a[k]);
    return v;
  };
  const auto df = [&](double s) {
    double v = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) v -= w[k] * a[k] / ((s + a[k]) * (s + a[k]));
    return v;
  };
  E0 = 1.0 / J0;
  PronySeries out;
  for (std::size_t r = 0; r < order.size(); ++r) {
    // the zero between −a[order[r+1]] (f → +∞ to its right) and −a[order[r]] (f → −∞ to its left)
    const double right = -a[order[r]];
    double left = r + 1 < order.size() ? -a[order[r + 1]] : right - 1.0;
    if (r + 1 == order.size())
      while (f(left) < 0.0) left = right + 2.0 * (left - right);  // f → J0 > 0 as s → −∞
    double lo = left, hi = right;                                 // f(lo) > 0 > f(hi)
    for (int it = 0; it < 200 && hi - lo > 1e-15 * std::abs(hi); ++it) {
      const double mid = 0.5 * (lo + hi);
      (f(mid) > 0.0 ? lo : hi) = mid;
    }
    const double z = 0.5 * (lo + hi);
    out.times.push_back(-1.0 / z);
    out.weights.push_back(1.0 / (z * df(z)) / E0);
  }
  return out;
}

PronyFit fit_creep(const std::vector<double>& t, const std::vector<double>& J, int per_decade) {
  check_curve(t, J, per_decade, true);
  const std::vector<double> lambda = time_grid(t, per_decade);
  const BasisFit b = fit_basis(t, J, lambda, true);
  if (!(b.c(0) > 0.0))
    throw flexgrip::InputError("creep data: the fit finds no instantaneous compliance (J(0+) = 0); is the first time too late?");
  std::vector<double> Jk(lambda.size());
  for (std::size_t i = 0; i < Jk.size(); ++i)
    if (const double ci = b.c(static_cast<Eigen::Index>(i) + 1); ci > 1e-12 * b.c.sum()) Jk[i] = ci;
  PronyFit f;
  f.series = relaxation_from_creep(b.c(0), lambda, Jk, f.instantaneous);
  f.rms_residual = b.rms;
  f.max_residual = b.max;
  return f;
}

}  // namespace flexgrip::fem
