#include "reduction/hinge_model.hpp"
#include "errors/errors.hpp"

#include "fem/material/neo_hookean.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace flexgrip::reduction {

HingeModel hinge_model_from_fem(const fem::HingeResponse& r) {
  if (r.curve.size() < 3)
    throw flexgrip::InputError(fmt::format(
        "hinge {}: the FEM curve has {} points; the hinge model needs at least 3 (hinges.angle_intervals >= 1)", r.id, r.curve.size()));
  const auto at_zero = std::find_if(r.support.begin(), r.support.end(), [](const auto& s) { return std::abs(s.angle) < 1e-12; });
  if (at_zero == r.support.end())
    throw flexgrip::InputError(fmt::format("hinge {}: the hinge model needs the support stiffness at 0 deg", r.id));
  HingeModel m;
  m.id = r.id;
  m.k0 = r.small_angle_stiffness;
  // moment: (M − K0 θ) = m2 θ² + m3 θ³; centre path: d = a1 θ + a2 θ²
  const auto n = static_cast<Eigen::Index>(r.curve.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  Eigen::MatrixXd D(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& c = r.curve[static_cast<std::size_t>(i)];
    A(i, 0) = c.angle * c.angle;
    A(i, 1) = c.angle * c.angle * c.angle;
    b(i) = c.moment - m.k0 * c.angle;
    D.row(i) = c.translation.transpose();
    m.fitted_range = std::max(m.fitted_range, std::abs(c.angle));
  }
  const Eigen::Vector2d mc = A.colPivHouseholderQr().solve(b);
  m.m2 = mc(0);
  m.m3 = mc(1);
  const Eigen::Index terms = std::min<Eigen::Index>(4, n - 1);
  Eigen::MatrixXd P(n, terms);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = r.curve[static_cast<std::size_t>(i)].angle;
    for (Eigen::Index k = 0; k < terms; ++k) P(i, k) = std::pow(t, static_cast<double>(k + 1));
  }
  const Eigen::MatrixXd path = P.colPivHouseholderQr().solve(D);  // rows a1, a2, ...
  Eigen::Vector2d* coefficient[] = {&m.a1, &m.a2, &m.a3, &m.a4};
  for (Eigen::Index k = 0; k < terms; ++k) *coefficient[k] = path.row(k).transpose();
  // support: the block's translational stiffness with its rotation held (the energy's ∂²/∂d² at
  // fixed θ), at 0° and, as a compliance, over the stroke
  const auto translational = [](const Eigen::MatrixXd& K) -> Eigen::Matrix2d {
    // 2-D: (u_x, u_y, θ); 3-D: (u_x, u_y, u_z, a, b, c), the out-of-plane DOFs relaxed
    if (K.rows() == 3) return K.topLeftCorner<2, 2>();
    const Eigen::MatrixXd held = K.topLeftCorner(5, 5);
    return Eigen::Matrix2d(held.inverse().topLeftCorner<2, 2>().inverse());
  };
  m.support = translational(at_zero->matrix);
  std::vector<std::pair<double, Eigen::Matrix2d>> stroke;  // (θ, C(θ) − C(0))
  const Eigen::Matrix2d c0 = m.support.inverse();
  for (const auto& s : r.support)
    if (s.angle != 0.0) stroke.emplace_back(s.angle, Eigen::Matrix2d(translational(s.matrix).inverse() - c0));
  if (stroke.size() >= 4) {
    Eigen::MatrixXd S(static_cast<Eigen::Index>(stroke.size()), 4);
    Eigen::MatrixXd dC(static_cast<Eigen::Index>(stroke.size()), 3);
    for (std::size_t i = 0; i < stroke.size(); ++i) {
      const auto& [t, c] = stroke[i];
      for (Eigen::Index k = 0; k < 4; ++k) S(static_cast<Eigen::Index>(i), k) = std::pow(t, static_cast<double>(k + 1));
      dC.row(static_cast<Eigen::Index>(i)) << c(0, 0), 0.5 * (c(0, 1) + c(1, 0)), c(1, 1);
    }
    const Eigen::MatrixXd terms_c = S.colPivHouseholderQr().solve(dC);
    for (std::size_t k = 0; k < 4; ++k) m.compliance[k] = terms_c.row(static_cast<Eigen::Index>(k)).transpose();
  }
  if (r.axial.size() >= 2) m.dk_dn = (r.axial.back().stiffness - r.axial.front().stiffness) / (r.axial.back().load - r.axial.front().load);
  // gauges: the same polynomial basis as the centre path; the load slope through the origin
  const std::size_t gauges = r.curve.front().gauge_strains.size();
  for (std::size_t g = 0; g < gauges; ++g) {
    Eigen::VectorXd e(n);
    for (Eigen::Index i = 0; i < n; ++i) e(i) = r.curve[static_cast<std::size_t>(i)].gauge_strains.at(g);
    GaugeFit fit;
    fit.where = r.gauges.at(g);
    fit.coefficients.head(terms) = P.colPivHouseholderQr().solve(e);
    // the load's part: Δε = ε(θ, N) − ε(θ, 0) = N·(s0 + s1 θ + s2 θ² + s3 θ³)
    std::vector<std::array<double, 3>> rows;  // (N, θ, Δε)
    for (const auto& a : r.axial) {
      rows.push_back({a.load, 0.0, a.gauge_strains.at(g)});
      for (const auto& c : a.curve) {
        const auto unloaded = std::find_if(r.curve.begin(), r.curve.end(), [&](const auto& x) { return x.angle == c.angle; });
        if (unloaded != r.curve.end()) rows.push_back({a.load, c.angle, c.gauge_strains.at(g) - unloaded->gauge_strains.at(g)});
      }
    }
    const Eigen::Index k = rows.size() > r.axial.size() ? 4 : 1;
    if (!rows.empty()) {
      Eigen::MatrixXd L(static_cast<Eigen::Index>(rows.size()), k);
      Eigen::VectorXd d(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto [N, t, de] = rows[i];
        for (Eigen::Index j = 0; j < k; ++j) L(static_cast<Eigen::Index>(i), j) = N * std::pow(t, static_cast<double>(j));
        d(static_cast<Eigen::Index>(i)) = de;
      }
      fit.load_coefficients.head(k) = L.colPivHouseholderQr().solve(d);
    }
    m.gauges.push_back(fit);
  }
  return m;
}

fem::HingeAnalysisOptions model_analysis(double stroke, const std::vector<fem::StrainGauge>& gauges) {
  fem::HingeAnalysisOptions o;
  o.max_angle = stroke;
  o.angle_intervals = std::max(1, static_cast<int>(std::ceil(stroke / (5.0 * std::numbers::pi / 180.0) - 1e-9)));
  o.axial_loads = {-1.0, 1.0};
  o.support_angles = stroke_angles(o);
  o.gauges = gauges;
  return o;
}

std::vector<HingeModel> fem_hinge_models(const std::vector<mesh::HingeGeometry>& hinges, double E, double nu, int threads,
                                         const std::vector<fem::StrainGauge>& gauges, double stroke) {
  const fem::HingeAnalysisOptions o = model_analysis(stroke, gauges);
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(E, nu));
  const auto responses = fem::analyse_hinges<2>(hinges, law, E, nu, o, threads);
  std::vector<HingeModel> out;
  for (const auto& r : responses) {
    if (!r.converged) throw flexgrip::NoConvergence("hinge model: " + r.message);
    out.push_back(hinge_model_from_fem(r));
  }
  return out;
}

HingeModel scaled(const HingeModel& h, double c) {
  if (!(c > 0.0 && std::isfinite(c))) throw std::invalid_argument(fmt::format("scaled hinge model: factor {:g}; expected > 0", c));
  HingeModel m = h;
  m.k0 *= c;
  m.m2 *= c;
  m.m3 *= c;
  m.support *= c;
  for (auto& term : m.compliance) term /= c;
  for (auto& g : m.gauges) g.load_coefficients /= c;
  return m;
}

std::vector<double> stroke_angles(const fem::HingeAnalysisOptions& o) {
  std::vector<double> out{0.0};
  for (int k = 1; k <= o.angle_intervals; ++k)
    for (const double side : {1.0, -1.0}) out.push_back(side * o.max_angle * k / o.angle_intervals);
  return out;
}

Eigen::Matrix2d HingeModel::support_at(double theta) const {
  if (!varying_support()) return support;
  const auto c = compliance_at(theta, theta, [](double x) { return x; });
  Eigen::Matrix2d C;
  C << c[0], c[1], c[1], c[2];
  return C.inverse();
}

HingeModel hinge_model_from_table(int id, double k, const Eigen::Matrix2d& support) {
  HingeModel m;
  m.id = id;
  m.k0 = k;
  m.support = support;
  return m;
}

}  // namespace flexgrip::reduction
