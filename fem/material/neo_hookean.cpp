#include "fem/material/neo_hookean.hpp"
#include "errors/errors.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>

namespace flexgrip::fem {

Lame lame_parameters(double E, double nu) {
  char buf[64];
  if (!(E > 0.0) || !std::isfinite(E)) {
    std::snprintf(buf, sizeof buf, "%g Pa", E);
    throw flexgrip::InputError(std::string("material.youngs_modulus: ") + buf + " is not valid; must be > 0");
  }
  if (!(nu > -1.0 && nu < 0.5)) {
    std::snprintf(buf, sizeof buf, "%g", nu);
    throw flexgrip::InputError(std::string("material.poisson_ratio: ") + buf + " is not valid; expected a value in (-1, 0.5)");
  }
  return {E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

NeoHookean::NeoHookean(Lame lame) : lame_(lame) {
  // The plane-stress stretch λ(d) = 1 + Σ a_k d^k, d = J₂ − 1, order by order from
  // μ(λ² − 1) + λ_L (ln(1 + d) + ln λ) = 0: with x = λ − 1, ln(1 + x) = Σ L_k d^k follows from
  // (1 + x) L' = x', and a_k enters order k as (2μ + λ_L) a_k.
  const double lambda = lame.lambda, mu = lame.mu;
  constexpr int n = PlaneStressSeries::order + 1;  // a_1 … a_9, the last for the error bound
  std::array<double, n + 1> x{}, L{};
  for (int k = 1; k <= n; ++k) {
    double x2 = 0.0;  // [x²]_k from a_1 … a_{k−1}
    for (int j = 1; j < k; ++j) x2 += x[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(k - j)];
    double lk = 0.0;  // L_k without its a_k term
    for (int j = 1; j < k; ++j) lk -= j * L[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(k - j)];
    lk /= k;
    const double log_d = (k % 2 == 1 ? 1.0 : -1.0) / k;  // [ln(1 + d)]_k
    x[static_cast<std::size_t>(k)] = -(mu * x2 + lambda * (log_d + lk)) / (2.0 * mu + lambda);
    L[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(k)] + lk;
  }
  for (int k = 0; k < PlaneStressSeries::order; ++k) series_.a[static_cast<std::size_t>(k)] = x[static_cast<std::size_t>(k) + 1];
  // the series alone where its first omitted term is below 1e-17 (|d| ≤ 0.019 for ν = 0.4)
  const double next = std::abs(x[static_cast<std::size_t>(n)]);
  series_.exact_within = next > 0.0 ? std::min(0.2, std::pow(1e-17 / next, 1.0 / n)) : 0.2;
}

MaterialResponse NeoHookean::evaluate(const Eigen::Matrix3d& F, Order order) const {
  MaterialResponse r;
  // With H = F − I, I₁ − 3 = 2 tr H + |H|² and J − 1 = I₁(H) + I₂(H) + I₃(H): computed this way the
  // energy of a small strain ε keeps its relative accuracy (|F|² − 3 loses ~1/ε² digits).
  const Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  const double trH = H.trace();
  const double Jm1 = trH + 0.5 * (trH * trH - (H * H).trace()) + H.determinant();
  const double J = 1.0 + Jm1;
  if (!(J > 0.0)) {
    r.energy = std::numeric_limits<double>::infinity();
    r.first_piola.setZero();
    r.tangent.setZero();
    return r;
  }
  const double mu = lame_.mu, lambda = lame_.lambda;
  const double lnJ = std::log1p(Jm1);
  const Eigen::Matrix3d Finv = order == Order::energy ? Eigen::Matrix3d::Zero() : Eigen::Matrix3d(F.inverse());
  const Eigen::Matrix3d FinvT = Finv.transpose();
  r.energy = mu * (trH - lnJ) + 0.5 * mu * H.squaredNorm() + 0.5 * lambda * lnJ * lnJ;
  if (order == Order::energy) return r;
  r.first_piola = mu * (F - FinvT) + lambda * lnJ * FinvT;
  if (order == Order::stress) return r;
  // ∂P_iJ/∂F_kL = μ δ_ik δ_JL + (μ − λ ln J) F⁻¹_Li F⁻¹_Jk + λ F⁻¹_Ji F⁻¹_Lk
  const double c = mu - lambda * lnJ;
  for (int i = 0; i < 3; ++i)
    for (int Jx = 0; Jx < 3; ++Jx)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L)
          r.tangent(3 * i + Jx, 3 * k + L) =
              (i == k && Jx == L ? mu : 0.0) + c * Finv(L, i) * Finv(Jx, k) + lambda * Finv(Jx, i) * Finv(L, k);
  return r;
}

namespace {

/// The out-of-plane stretch of plane stress and ln J there.
struct StretchRoot {
  double stretch;
  double ln_j;  ///< ln(J₂ λ)
};

/// The root λ of μ(λ² − 1) + λ_L ln(J₂ λ) = 0, J₂ = 1 + d. Up to |d| = series.exact_within
/// (0.019 for ν = 0.4; most points of a hinge) its Taylor series to eighth order is the root to
/// round-off; up to 0.2 the series starts Newton (3e-9 off at |d| = 0.03 with four terms, far
/// less with eight), beyond it the linearisation does. Newton's error after a step δ is
/// |r''/2r'| δ² ≤ δ²/2 here, so a step below 1e-8 leaves it at round-off; the logarithm at the
/// last iterate is carried through that step to second order instead of evaluated again (its
/// error O(δ³)).
StretchRoot stretch_root(double mu, double lambda, const PlaneStressSeries& series, double d) {
  const auto& a = series.a;
  double l = 1.0 + a[0] * d;
  if (std::abs(d) <= 0.2) {
    double p = a[PlaneStressSeries::order - 1];
    for (int k = PlaneStressSeries::order - 2; k >= 0; --k) p = a[static_cast<std::size_t>(k)] + d * p;
    l = 1.0 + d * p;
    if (std::abs(d) <= series.exact_within) return {l, std::log1p(d + (l - 1.0) + d * (l - 1.0))};
  }
  if (!(l > 0.0)) l = 1.0;
  for (int it = 0; it < 30; ++it) {
    const double lm1 = l - 1.0;
    const double ln_j = std::log1p(d + lm1 + d * lm1);
    const double r = mu * (l * l - 1.0) + lambda * ln_j;
    const double dr = 2.0 * mu * l + lambda / l;
    double step = -r / dr;
    while (l + step <= 0.0) step *= 0.5;
    if (std::abs(step) <= 1e-8 * l) {
      // the step as taken (next − l is exact): ln J must belong to the stretch returned, or the
      // small-strain energy, O(ε²) from terms O(ε), loses digits to the last bit of λ
      const double next = l + step;
      const double x = (next - l) / l;
      return {next, ln_j + x - 0.5 * x * x};
    }
    l += step;
  }
  return {l, std::log1p(d + (l - 1.0) + d * (l - 1.0))};
}

}  // namespace

double NeoHookean::plane_stress_stretch(const Eigen::Matrix2d& F) const {
  const double J2 = F.determinant();
  if (!(J2 > 0.0)) return 1.0;
  const Eigen::Matrix2d H = F - Eigen::Matrix2d::Identity();
  return stretch_root(lame_.mu, lame_.lambda, series_, H.trace() + H.determinant()).stretch;
}

PlaneResponse NeoHookean::plane_stress(const Eigen::Matrix2d& F, Order order) const {
  PlaneResponse r;
  const double mu = lame_.mu, lambda = lame_.lambda;
  // as evaluate(): J − 1 and I₁ − 3 from H = F − I keep a small strain's energy accurate
  const Eigen::Matrix2d H = F - Eigen::Matrix2d::Identity();
  const double j2m1 = H.trace() + H.determinant();
  if (!(1.0 + j2m1 > 0.0)) {
    r.energy = std::numeric_limits<double>::infinity();
    r.first_piola.setZero();
    r.tangent.setZero();
    return r;
  }
  const auto [l, lnJ] = stretch_root(mu, lambda, series_, j2m1);
  const double lm1 = l - 1.0;
  r.stretch_33 = l;
  r.energy = mu * (H.trace() + lm1 - lnJ) + 0.5 * mu * (H.squaredNorm() + lm1 * lm1) + 0.5 * lambda * lnJ * lnJ;
  if (order == Order::energy) return r;
  const Eigen::Matrix2d Finv = F.inverse();
  const Eigen::Matrix2d FinvT = Finv.transpose();
  r.first_piola = mu * (F - FinvT) + lambda * lnJ * FinvT;
  if (order == Order::stress) return r;
  const double c = mu - lambda * lnJ;
  const double a33 = mu + (c + lambda) / (l * l);  // ∂P_33/∂F_33
  Eigen::Vector4d a3;                              // ∂P_iJ/∂F_33 = λ_L F⁻¹_Ji / λ
  for (int i = 0; i < 2; ++i)
    for (int J = 0; J < 2; ++J) a3(2 * i + J) = lambda * Finv(J, i) / l;
  for (int i = 0; i < 2; ++i)
    for (int J = 0; J < 2; ++J)
      for (int k = 0; k < 2; ++k)
        for (int L = 0; L < 2; ++L)
          r.tangent(2 * i + J, 2 * k + L) =  // products paired so that the tangent is symmetric to the bit
              (i == k && J == L ? mu : 0.0) + c * (Finv(L, i) * Finv(J, k)) + lambda * (Finv(J, i) * Finv(L, k));
  if (a33 > 0.0) r.tangent -= a3 * a3.transpose() / a33;
  return r;
}

}  // namespace flexgrip::fem
