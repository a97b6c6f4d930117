// A TFCH hinge model inside a PRBM against the hinge's own 2-D FEM loaded the same way: held at
// an angle with no load, under axial loads with rotation, on a lever, and read by strain gauges
// (issue 32: the load dependence must act on the force the hinge transmits).
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "mesh/hinge_geometry.hpp"
#include "reduction/hinge_model.hpp"
#include "reduction/planar_mechanism.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

namespace ff = flexgrip::fem;
namespace fr = flexgrip::reduction;
namespace fb = flexgrip::blm;

namespace {

constexpr double E = 1.42e9, nu = 0.4, deg = std::numbers::pi / 180.0;

/// The 2-D FEM of a thesis hinge: the stroke ±30° in 5° steps, again under each axial load.
ff::HingeResponse fem(int id, std::vector<double> loads, std::vector<ff::StrainGauge> gauges = {}) {
  ff::HingeAnalysisOptions o;
  o.axial_loads = std::move(loads);
  o.axial_strokes = true;
  o.support_angles = {0.0};
  o.gauges = std::move(gauges);
  const auto law = std::make_shared<ff::NeoHookean>(ff::lame_parameters(E, nu));
  auto r = ff::analyse_hinge_2d(flexgrip::mesh::thesis_hinges()[static_cast<std::size_t>(id - 1)], law, E, nu, o);
  EXPECT_TRUE(r.converged) << r.message;
  return r;
}

/// The hinge model as the gripper gets it (fem_hinge_models: axial loads ±1 N, the support at the
/// stroke's checkpoints), optionally with gauges.
fr::HingeModel model(int id, const std::vector<ff::StrainGauge>& gauges = {}) {
  return fr::fem_hinge_models({flexgrip::mesh::thesis_hinges()[static_cast<std::size_t>(id - 1)]}, E, nu, 1, gauges).front();
}

/// The hinge between the ground (the FEM's fixed block) and a lever (its moving block), bisector
/// along world +y as in the FEM's frame, deflected by `angle` where the lever has not turned. The
/// actuator force f_a pushes the lever's origin along +y, a dead load as the FEM's axial one:
/// at the crossing point (lever = 0) or at the end of a lever `lever` m long along +x. A guide
/// holds the lever's rotation with `hold` N·m/rad (0: free); a far circle that touches nothing is
/// the object.
fr::Mechanism hinge_on_lever(const fr::HingeModel& hm, double angle, double lever, double hold) {
  fr::Mechanism m;
  m.bodies = {{"ground", Eigen::Vector2d::Zero()}, {"lever", Eigen::Vector2d(lever, 0.0)}, {"object", Eigen::Vector2d(1.0, 1.0)}};
  fr::Hinge h;
  h.name = "tfch";
  h.body_a = 0;
  h.body_b = 1;
  h.point = Eigen::Vector2d::Zero();
  h.bisector = std::numbers::pi / 2;
  h.model = hm;
  h.neutral = -angle;  // θ = φ_lever + angle
  m.hinges = {h};
  if (hold > 0.0) {
    fr::Guide g;
    g.name = "hold";
    g.body_a = 0;
    g.body_b = 1;
    g.stiffness_along = 0.0;
    g.stiffness_across = 1e-9;
    g.stiffness_rotation = hold;
    m.guides = {g};
  }
  fr::Contact c;
  c.name = "nothing";
  c.body = 0;
  c.point = Eigen::Vector2d(1.0, 0.5);
  c.normal = Eigen::Vector2d::UnitY();
  c.radius = 0.01;
  m.contacts = {c};
  m.circles = 1;
  m.object = 2;
  m.slider = 1;
  m.actuation = Eigen::Vector2d::UnitY();
  m.sensors.clear();
  m.validate();
  return m;
}

fb::ParamVector far_circle() { return (fb::ParamVector(4) << 1.0, 1.0, 0.0, 0.0).finished(); }

/// Tighter than the default (1e-9 of the load scale), short of the round-off floor of a hinge
/// whose support is 1e6 N/m under a load of 0.1 N.
fr::SolveOptions tight() {
  fr::SolveOptions o;
  o.tolerance = 1e-11;
  return o;
}

struct Held {
  double angle = 0.0;   ///< θ, rad
  double moment = 0.0;  ///< N·m, what the guide holds
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
};

/// The hinge held at `angle` (a guide of 1e7 N·m/rad) under the axial load `axial`.
Held held(const fr::HingeModel& hm, double angle, double axial, bool load_dependence = true) {
  const double hold = 1e7;
  fr::Mechanism m = hinge_on_lever(hm, angle, 0.0, hold);
  m.load_dependence = load_dependence;
  fb::InputVector u(3);
  u << 0.0, 0.0, axial;
  const auto e = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
  EXPECT_TRUE(e.converged) << e.message;
  return {angle + e.q(2), -hold * e.q(2), Eigen::Vector2d(e.q(0), e.q(1))};
}

}  // namespace

TEST(HingeInMechanism, HeldAtAnAngleWithNoLoadItAnswersWithTheFemCurve) {
  // the finding: 0.91 / 0.47 / 0.30 / 0.22 × the FEM curve at 2° / 8° / 13° / 17° under
  // the old load dependence; the hinge now follows the FEM's free stroke, moment and path
  for (const int id : {1, 3}) {
    const auto r = fem(id, {});
    const auto hm = model(id);
    for (const auto& c : r.curve) {
      if (c.angle == 0.0) continue;
      const Held h = held(hm, c.angle, 0.0);
      EXPECT_NEAR(h.moment, c.moment, 1e-3 * std::abs(c.moment)) << "hinge " << id << " at " << c.angle / deg << " deg";
      // the path, within 1e-3 of the stroke's centre shift (the fit's residual, 4e-8 m at ±4°)
      EXPECT_NEAR((h.translation - c.translation).norm(), 0.0, 1e-3 * r.curve.back().translation.norm()) << id << " at " << c.angle / deg;
    }
  }
}

TEST(HingeInMechanism, UnderAxialLoadAndRotationMomentAndSupportFollowTheFem) {
  // the model is fitted at ±1 N (and its support at no load); the FEM is loaded with ±1 N and
  // ±10 N along the bisector at every angle of the stroke. The hinge transmits the load it is
  // given (the old model's fictitious tension: 34 N at 13° with none applied), its moment is the
  // FEM's within 1 %, and the support's give d(θ, N) − d(θ, 0) is the FEM's within 1 % at ±1 N.
  // At ±10 N the FEM's give is 4 % stiffer in tension than in compression, a second order in N a
  // linear support cannot follow: there its part odd in N, ½(d(θ, N) − d(θ, −N)), within 1 %.
  const auto r = fem(1, {-10.0, -1.0, 1.0, 10.0});
  const auto hm = model(1);
  double worst_moment = 0.0, worst_give = 0.0;
  for (std::size_t l = 0; l < r.axial.size(); ++l) {
    const auto& a = r.axial[l];
    const auto& opposite = r.axial[r.axial.size() - 1 - l];
    ASSERT_EQ(a.curve.size(), r.curve.size() - 1);
    ASSERT_EQ(opposite.load, -a.load);
    for (std::size_t k = 0; k < a.curve.size(); ++k) {
      const auto& c = a.curve[k];
      const auto unloaded = std::find_if(r.curve.begin(), r.curve.end(), [&](const auto& x) { return x.angle == c.angle; });
      fr::Mechanism m = hinge_on_lever(hm, c.angle, 0.0, 1e7);
      fb::InputVector u(3);
      u << 0.0, 0.0, a.load;
      const Held h = held(hm, c.angle, a.load);
      const Held h0 = held(hm, c.angle, 0.0);
      const double dm = std::abs(h.moment - c.moment) / std::abs(c.moment);
      const Eigen::Vector2d give = std::abs(a.load) < 5.0 ? Eigen::Vector2d(c.translation - unloaded->translation)
                                                          : Eigen::Vector2d(0.5 * (c.translation - opposite.curve[k].translation));
      const double dg = (h.translation - h0.translation - give).norm() / give.norm();
      EXPECT_LT(dm, 0.01) << a.load << " N at " << c.angle / deg << " deg: " << h.moment << " against " << c.moment;
      EXPECT_LT(dg, 0.01) << a.load << " N at " << c.angle / deg << " deg: give " << (h.translation - h0.translation).transpose()
                          << " against " << give.transpose();
      worst_moment = std::max(worst_moment, dm);
      worst_give = std::max(worst_give, dg);
      // what the hinge transmits, read by a link-force sensor along the bisector: the load itself
      fr::Sensor s;
      s.name = "link";
      s.kind = fr::SensorKind::link_force;
      s.index = 0;
      s.link_body = 1;
      s.other_end = Eigen::Vector2d(0.0, 0.05);
      m.sensors = {s};
      const auto e = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
      ASSERT_TRUE(e.converged) << e.message;
      // (the lever is held unturned: the deflection is the hinge's neutral angle; tension > 0)
      EXPECT_NEAR(e.sensor_readings(0), a.load, 1e-6 * std::abs(a.load)) << a.load << " N at " << c.angle / deg << " deg";
    }
  }
  // the load is felt: 10 N moves the moment at the stroke's end (30°) by far more than the tolerance
  const auto& tension = r.axial.back().curve.back();
  EXPECT_GT(std::abs(tension.moment - r.curve.back().moment), 0.2 * std::abs(r.curve.back().moment));
  std::printf("axial loads ±1, ±10 N over ±30°: moment within %.3g %%, support's give within %.3g %%\n", 100 * worst_moment,
              100 * worst_give);
}

TEST(HingeInMechanism, WithoutLoadDependenceTheAxialLoadLeavesTheMomentAlone) {
  const auto hm = model(1);
  for (const double angle : {8 * deg, 20 * deg}) {
    const Held free = held(hm, angle, 0.0, false);
    const Held loaded = held(hm, angle, 10.0, false);
    EXPECT_NEAR(loaded.moment, free.moment, 1e-9 * std::abs(free.moment)) << angle / deg;
    EXPECT_NEAR(free.moment, hm.moment(angle), 1e-6 * std::abs(free.moment)) << angle / deg;
  }
}

TEST(HingeInMechanism, TheFemsLoadDependenceIsThePathsByReciprocity) {
  // dK/dN, measured as the small-angle stiffness's slope in the axial load, against −2·a2_y, the
  // curvature of the unloaded path (∂M/∂N = −∂d_y/∂θ): one effect seen twice
  for (const int id : {1, 2, 3, 4, 5, 6, 7}) {
    const auto hm = model(id);
    EXPECT_NEAR(-2.0 * hm.a2.y(), hm.dk_dn, 1e-3 * std::abs(hm.dk_dn)) << "hinge " << id;
  }
}

TEST(HingeInMechanism, ALeverLoadedHingeTurnsToTheFemsAngle) {
  // a force along the bisector at the end of a 100 mm lever across it: the FEM is in equilibrium
  // at θ when M_FEM(θ, F) = F·L·cos θ (the moment about the displaced crossing point); F is made
  // consistent with the FEM loaded by it (two rounds), and the PRBM loaded with F must turn to θ
  constexpr double lever = 0.1;
  const auto hm = model(1);
  const auto unloaded = fem(1, {});
  for (std::size_t k = unloaded.curve.size() / 2 + 1; k < unloaded.curve.size(); ++k) {
    const double theta = unloaded.curve[k].angle;
    double F = unloaded.curve[k].moment / (lever * std::cos(theta));
    for (int round = 0; round < 2; ++round) {
      const auto r = fem(1, {F});
      F = r.axial.front().curve[k - 1].moment / (lever * std::cos(theta));
    }
    fr::Mechanism m = hinge_on_lever(hm, 0.0, lever, 0.0);
    fb::InputVector u(3);
    u << 0.0, 0.0, F;
    const auto e = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
    ASSERT_TRUE(e.converged) << e.message;
    EXPECT_NEAR(e.q(2), theta, 0.005 * theta) << "F = " << F << " N";
    std::printf("lever: F = %.4f N, FEM %.1f deg, PRBM %.4f deg (%+.3f %%), %d Newton iterations\n", F, theta / deg, e.q(2) / deg,
                100 * (e.q(2) / theta - 1), e.iterations);
    EXPECT_LT(e.iterations, 40) << "F = " << F << " N";  // the old model: 180-1 087, and a snap to 24.9° at 4.4°
  }
}

TEST(HingeInMechanism, AGaugeReadsTheLoadTheHingeCarriesAndNoneWhenItCarriesNone) {
  // gauges on both leaves near the roots; the model fitted with ±1 N. Under no load the PRBM's
  // gauge is the FEM's unloaded reading (the finding: +2 081 µε at 17° from a tension that
  // was not there). Under load the fit is linear in N while the FEM's load part is not (at 20°,
  // 2 N, 31 % larger in tension than in compression): the PRBM's part odd in N,
  // ½(ε(θ, N) − ε(θ, −N)), against the FEM's at ±2 N and ±10 N within 1 % of that part's largest
  // over the ±30° stroke. (Pointwise it is within 1 % to 20°; between 20° and 30° the part changes
  // sign on both gauges, where a pointwise ratio means nothing: 3.2e-6 off at 25° on gauge 1,
  // whose part peaks at 4.5e-4.)
  const std::vector<ff::StrainGauge> where{{1, 0.15, 1}, {2, 0.15, 1}};
  const auto hm = model(1, where);
  const auto r = fem(1, {-10.0, -2.0, 2.0, 10.0}, where);
  const auto reading = [&](double angle, double axial, std::size_t g) {
    fr::Mechanism m = hinge_on_lever(hm, angle, 0.0, 1e7);
    fr::Sensor s;
    s.name = "gauge";
    s.kind = fr::SensorKind::strain_gauge;
    s.index = 0;
    s.gauge = where[g];
    m.sensors = {s};
    m.validate();
    fb::InputVector u(3);
    u << 0.0, 0.0, axial;
    const auto e = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
    EXPECT_TRUE(e.converged) << e.message;
    return e.sensor_readings(0);
  };
  double worst = 0.0;
  const auto load_part = [&](std::size_t g, const ff::HingeCurvePoint& c, std::size_t l) {
    const auto at = [&](const ff::AxialLoadPoint& a) {
      return std::find_if(a.curve.begin(), a.curve.end(), [&](const auto& x) { return x.angle == c.angle; })->gauge_strains[g];
    };
    return 0.5 * (at(r.axial[l]) - at(r.axial[r.axial.size() - 1 - l]));
  };
  for (std::size_t g = 0; g < where.size(); ++g) {
    double peak = 0.0;
    for (const auto& c : r.curve) peak = std::max(peak, std::abs(c.gauge_strains[g]));
    for (std::size_t k = 0; k < r.curve.size(); ++k) {
      const auto& c = r.curve[k];
      if (c.angle == 0.0) continue;
      EXPECT_NEAR(reading(c.angle, 0.0, g), c.gauge_strains[g], 0.01 * peak)
          << "gauge " << g + 1 << " at " << c.angle / deg << " deg, no load";
      for (std::size_t l = r.axial.size() / 2; l < r.axial.size(); ++l) {
        const double N = r.axial[l].load;
        ASSERT_EQ(r.axial[r.axial.size() - 1 - l].load, -N);
        double scale = 0.0;  // the load part's largest over the stroke at this load
        for (const auto& other : r.curve)
          if (other.angle != 0.0) scale = std::max(scale, std::abs(load_part(g, other, l)));
        const double fem_odd = load_part(g, c, l);
        const double prbm_odd = 0.5 * (reading(c.angle, N, g) - reading(c.angle, -N, g));
        EXPECT_NEAR(prbm_odd, fem_odd, 0.01 * scale) << "gauge " << g + 1 << " at " << c.angle / deg << " deg, ±" << N << " N";
        worst = std::max(worst, std::abs(prbm_odd - fem_odd) / scale);
      }
    }
  }
  std::printf("gauges: the load's part odd in N within %.3g %% of its largest at ±2 N and ±10 N over ±30°\n", 100 * worst);
}

TEST(HingeInMechanism, TheSupportsComplianceContinuesAlongItsTangentAndMirrors) {
  // the fitted model: K_t halves over the stroke (the FEM's 9.6e5 → 4.7e5 N/m for hinge 1)
  const auto hm = model(1);
  EXPECT_LT(hm.support_at(20 * deg)(1, 1), 0.6 * hm.support(1, 1));
  EXPECT_GT(hm.support_at(20 * deg)(1, 1), 0.4 * hm.support(1, 1));
  // beyond the fitted ±30° C(θ) goes on along its tangent: continuous in value and slope
  const double r = hm.fitted_range, h = 1e-6;
  const auto C = [&](double t) { return Eigen::Matrix2d(hm.support_at(t).inverse()); };
  EXPECT_LT((C(r + h) - C(r - h)).norm(), 1e-5 * C(r).norm());
  const Eigen::Matrix2d inside = (C(r) - C(r - h)) / h, outside = (C(r + h) - C(r)) / h;
  EXPECT_LT((inside - outside).norm(), 1e-3 * inside.norm());
  EXPECT_LT(((C(r + 0.2) - C(r)) / 0.2 - outside).norm(), 1e-6 * outside.norm());  // straight beyond
  // the mirrored hinge's compliance is M C(−θ) M with M = diag(−1, 1)
  fr::HingeModel skew = hm;
  skew.compliance[0] = Eigen::Vector3d(1e-7, 3e-8, -2e-7);  // odd terms a symmetric hinge lacks
  skew.compliance[2] = Eigen::Vector3d(-4e-8, 1e-8, 5e-8);
  const fr::HingeModel image = fr::mirrored(skew);
  const Eigen::Matrix2d M = Eigen::Vector2d(-1.0, 1.0).asDiagonal();
  for (const double t : {-0.3, -0.1, 0.05, 0.2, 0.4})
    EXPECT_LT((image.support_at(t).inverse() - M * skew.support_at(-t).inverse() * M).norm(), 1e-12 * skew.support_at(t).inverse().norm())
        << t;
}

TEST(HingeInMechanism, APullNoContactTakesIsAllOnTheObjectsSupports) {
  // reduction::support_load: the far circle touches nothing, so the object's support spring
  // carries the whole external force (share 1), and no moment. (f_e's potential is +f_e·u of the
  // object, the PRBM's sign: it acts on the object as −f_e, and the support answers with +f_e.)
  const auto hm = model(1);
  const fr::Mechanism m = hinge_on_lever(hm, 5 * deg, 0.0, 1e7);
  fb::InputVector u(3);
  u << 0.3, -0.4, 0.0;
  const auto e = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
  ASSERT_TRUE(e.converged) << e.message;
  const auto s = fr::support_load(m, e, u);
  EXPECT_NEAR((s.force - u.head<2>()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.share, 1.0, 1e-9);
  EXPECT_NEAR(s.moment, 0.0, 1e-12);
  // with no pull, the share is against the largest contact force; with none at all it is 0
  u.head<2>().setZero();
  const auto rest = fr::solve_equilibrium(m, far_circle(), u, nullptr, nullptr, nullptr, tight());
  ASSERT_TRUE(rest.converged) << rest.message;
  EXPECT_EQ(fr::support_load(m, rest, u).share, 0.0);
}

TEST(HingeInMechanism, AHingeOfAStifferMaterialIsTheScaledModel) {
  // reduction::scaled: every modulus × c leaves a prescribed rotation's displacement field alone;
  // the model fitted to the FEM at 1.1 E equals the E model scaled by 1.1
  const std::vector<ff::StrainGauge> where{{1, 0.15, 1}};
  const auto base = model(1, where);
  const auto stiff = fr::fem_hinge_models({flexgrip::mesh::thesis_hinges()[0]}, 1.1 * E, nu, 1, where).front();
  const auto s = fr::scaled(base, 1.1);
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-7 * std::abs(b) + 1e-15; };
  EXPECT_TRUE(near(s.k0, stiff.k0)) << s.k0 << " " << stiff.k0;
  EXPECT_TRUE(near(s.m2, stiff.m2) || std::abs(s.m2 - stiff.m2) < 1e-7 * stiff.k0);
  EXPECT_TRUE(near(s.m3, stiff.m3)) << s.m3 << " " << stiff.m3;
  EXPECT_LT((s.support - stiff.support).norm(), 1e-7 * stiff.support.norm());
  for (std::size_t k = 0; k < 4; ++k) EXPECT_LT((s.compliance[k] - stiff.compliance[k]).norm(), 1e-6 * stiff.compliance[0].norm()) << k;
  EXPECT_LT((s.a2 - stiff.a2).norm(), 1e-7 * stiff.a2.norm());
  EXPECT_LT((s.gauges[0].coefficients - stiff.gauges[0].coefficients).norm(), 1e-7 * stiff.gauges[0].coefficients.norm());
  // the load slopes are secants over the fitted ±1 N, which on the stiffer hinge act as ±1/1.1 N
  // on the other: they agree to the load response's curvature, not to round-off
  const double dk = std::abs(s.dk_dn / stiff.dk_dn - 1.0);
  const double ds = (s.gauges[0].load_coefficients - stiff.gauges[0].load_coefficients).norm() / stiff.gauges[0].load_coefficients.norm();
  std::printf("scaled by 1.1 against the FEM at 1.1 E: dK/dN within %.2g, the gauge's load slope within %.2g (secants)\n", dk, ds);
  EXPECT_LT(dk, 1e-4);
  EXPECT_LT(ds, 1e-4);
  EXPECT_THROW((void)fr::scaled(base, 0.0), std::invalid_argument);
}

TEST(HingeInMechanism, ASpringHingeUnderLoadDependenceKeepsItsLinearMoment) {
  // a [[springs]] hinge (a table value: no path, constant K_t) has nothing for the load
  // dependence to act on: with it on, held at θ under ±10 N its moment is k·θ, and its support
  // gives the load over K_t along the bisector
  const Eigen::Matrix2d Kt = Eigen::Matrix2d::Identity() * 2e5;
  const auto spring = fr::hinge_model_from_table(9, 0.15, Kt);
  for (const double angle : {5 * deg, 20 * deg})
    for (const double load : {-10.0, 0.0, 10.0}) {
      const Held h = held(spring, angle, load);
      EXPECT_NEAR(h.moment, 0.15 * h.angle, 1e-9 * 0.15 * angle) << angle / deg << " deg, " << load << " N";  // at the held angle
      EXPECT_NEAR(h.translation.y(), load / 2e5, 1e-9 + 1e-6 * std::abs(load / 2e5)) << angle / deg << " deg, " << load << " N";
    }
}
