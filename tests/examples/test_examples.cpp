// The grippers of examples/: each study parsed as a user's file, its PRBM solved and linearised,
// and the BLM checked against finite differences of full re-solves, its symmetry where it has one,
// the closed loop (estimate → control law → PRBM) and, for the parallel jaw, a hand calculation.
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "reduction/continuum_gripper.hpp"
#include "reduction/planar_mechanism.hpp"
#include "study/grasp_check.hpp"
#include "study/models.hpp"
#include "study/study_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace fb = flexgrip::blm;
namespace fr = flexgrip::reduction;
namespace fs = flexgrip::study;

namespace {

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / std::max(b.norm(), 1e-300); }

fr::SolveOptions tight() {
  fr::SolveOptions o;
  o.tolerance = 1e-10;  // relative to the load: the hinge supports (1e7 N/m) leave a floor near 1e-11
  return o;
}

/// An example's study, mechanism, nominal grasp and BLM, built once per test binary.
struct Example {
  fs::Study study;
  fr::Mechanism mechanism;
  fr::Equilibrium nominal;
  fb::BlmModel blm;
};

/// The text of examples/NAME.toml.
std::string example_text(const std::string& name) {
  std::ifstream in(std::string(FLEXGRIP_EXAMPLES) + "/" + name + ".toml");
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Replaces the first `from` in `text` by `to`; a test failure when there is none.
void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

/// A study's frictionless gripper, its nominal grasp (tight tolerance) and the BLM there; throws
/// when the nominal grasp does not converge.
std::unique_ptr<Example> example_of(fs::Study study) {
  auto e = std::make_unique<Example>();
  e->study = std::move(study);
  e->mechanism = fs::frictionless(fs::gripper_mechanism(e->study));
  e->nominal = fr::solve_equilibrium(e->mechanism, e->study.x_bar, e->study.u_nominal, nullptr, nullptr, nullptr, tight());
  if (!e->nominal.converged) throw std::runtime_error(e->study.source + ": the nominal grasp did not converge: " + e->nominal.message);
  e->blm = fs::linearise_nominal(e->study, e->mechanism, e->nominal);
  return e;
}

const Example& example(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Example>> cache;
  auto& slot = cache[name];
  if (!slot) slot = example_of(flexgrip::study::load_study(std::string(FLEXGRIP_EXAMPLES) + "/" + name + ".toml"));
  return *slot;
}

}  // namespace

class EveryExample : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryExample, BlmDerivativesMatchCentralDifferencesOfFullResolves) {
  const auto& e = example(GetParam());
  const auto& m = e.mechanism;
  const int nx = m.param_count(), nu = m.input_count();
  const auto nc = static_cast<Eigen::Index>(m.contacts.size()), ns = static_cast<Eigen::Index>(m.sensors.size());
  Eigen::MatrixXd fd_f(nc, nx + nu), fd_s(ns, nx + nu);
  for (int j = 0; j < nx + nu; ++j) {
    const double h = j < nx ? 1e-5 : 1e-2;
    fb::ParamVector xp = e.study.x_bar, xm = e.study.x_bar;
    fb::InputVector up = e.study.u_nominal, um = e.study.u_nominal;
    if (j < nx) {
      xp(j) += h;
      xm(j) -= h;
    } else {
      up(j - nx) += h;
      um(j - nx) -= h;
    }
    const auto ep = fr::solve_equilibrium(m, xp, up, &e.nominal, nullptr, nullptr, tight());
    const auto em = fr::solve_equilibrium(m, xm, um, &e.nominal, nullptr, nullptr, tight());
    ASSERT_TRUE(ep.converged && em.converged) << "column " << j;
    fd_f.col(j) = (ep.contact_forces - em.contact_forces) / (2 * h);
    fd_s.col(j) = (ep.sensor_readings - em.sensor_readings) / (2 * h);
  }
  EXPECT_LT(relative(e.blm.J_f, fd_f.leftCols(nx)), 1e-4);
  EXPECT_LT(relative(e.blm.L_f, fd_f.rightCols(nu)), 1e-4);
  EXPECT_LT(relative(e.blm.J_z, fd_s.leftCols(nx)), 1e-4);
  // H_f: central difference of the exact J_f in the controlled actuator force
  const double h = 0.05;
  fb::InputVector up = e.study.u_nominal, um = e.study.u_nominal;
  up(e.blm.actuator) += h;
  um(e.blm.actuator) -= h;
  const auto ep = fr::solve_equilibrium(m, e.study.x_bar, up, &e.nominal, nullptr, nullptr, tight());
  const auto em = fr::solve_equilibrium(m, e.study.x_bar, um, &e.nominal, nullptr, nullptr, tight());
  const auto bp = fr::linearise(m, e.study.x_bar, up, ep);
  const auto bm = fr::linearise(m, e.study.x_bar, um, em);
  const Eigen::MatrixXd fd_h = (bp.J_f - bm.J_f) / (2 * h);
  EXPECT_LT((e.blm.H_f - fd_h).norm(), 1e-4 * std::max(fd_h.norm(), 1e-3 * e.blm.J_f.norm() / 20.0));
}

TEST_P(EveryExample, TheClosedLoopHoldsTheObjectInTheNonlinearModel) {
  // sampled objects → PRBM readings + noise → Kalman estimate → control law → PRBM
  const auto& e = example(GetParam());
  const auto prior = e.study.prior();
  fs::GraspCheckOptions o;
  o.samples = 40;
  o.sensors = e.study.chosen_sensors();
  o.direction = e.study.rank_direction;
  o.control = e.study.control_options();
  const auto g = fs::check_grasps(e.mechanism, e.blm, e.nominal, prior, e.study.sensors, o);
  EXPECT_EQ(g.failed, 0);
  EXPECT_EQ(g.infeasible, 0);
  EXPECT_GE(g.held, 38);  // each example's constraints hold jointly at 95 %: at most 2 of 40 objects lost
  EXPECT_GT(g.mean_external_force, 0.1);
}

TEST_P(EveryExample, TheObjectIsInEquilibriumUnderItsContactForces) {
  // Σ f_i n_i (each normal turned with its body) balances the object's support spring at ū
  const auto& e = example(GetParam());
  const auto& m = e.mechanism;
  const auto& q = e.nominal.q;
  const auto rotation = [&](int body) { return body == 0 ? 0.0 : q(3 * (body - 1) + 2); };
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double largest = 0.0;
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const auto& c = m.contacts[i];
    const double phi = rotation(c.body);
    const Eigen::Vector2d n(std::cos(phi) * c.normal.x() - std::sin(phi) * c.normal.y(),
                            std::sin(phi) * c.normal.x() + std::cos(phi) * c.normal.y());
    const double f = e.nominal.contact_forces(static_cast<Eigen::Index>(i));
    sum += f * n;
    largest = std::max(largest, std::abs(f));
  }
  const int o = 3 * (m.object - 1);
  const Eigen::Vector2d support = -m.object_support * Eigen::Vector2d(q(o), q(o + 1));
  EXPECT_LT((sum + support).norm(), 1e-8 * largest);
  EXPECT_GT(largest, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Examples, EveryExample, ::testing::Values("parallel-jaw", "thumb", "three-phalanx", "gauges"),
                         [](const auto& test) {
                           std::string n = test.param;
                           for (auto& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// ---------------------------------------------------------------- parallel jaw

namespace {

/// The hand calculation of docs/gripper-model.md: one slider travel s closes both jaws by
/// L·θ = L·(h/(c·a))·s. Potential ½K_eff s² − f_a s with eight parallelogram hinges (K, θ),
/// four drive-link hinges (k_d; at the slider s/c, at the drive pin s(1/c − h/(c·a))) and two
/// contacts (k_c, L·θ); the contact force is F = k_c·L·θ.
struct ParallelJaw {
  double L = 0.050, a = 0.025, c = 0.045, h = 0.045;  // m
  double K = 0.1, k_d = 0.05, k_c = 3000.0;           // N·m/rad, N·m/rad, N/m
  [[nodiscard]] double g() const { return h / (c * a); }
  [[nodiscard]] double stiffness() const {
    return 8 * K * g() * g() + 2 * k_d * (1 / (c * c) + std::pow(1 / c - g(), 2)) + 2 * k_c * std::pow(L * g(), 2);
  }
  [[nodiscard]] double contact_force(double fa) const { return k_c * L * g() * fa / stiffness(); }
};

}  // namespace

TEST(ParallelJaw, ContactForceEqualsTheHandCalculationAtSmallLoad) {
  const auto& e = example("parallel-jaw");
  const ParallelJaw hand;
  fb::InputVector u = e.study.u_nominal;
  u(2) = 0.02;  // N: rotations of 1e-5 rad, where the hand calculation's small-angle kinematics hold
  const auto s = fr::solve_equilibrium(e.mechanism, e.study.x_bar, u, &e.nominal, &e.study.x_bar, &e.study.u_nominal);
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_NEAR(s.contact_forces(0) / hand.contact_force(u(2)), 1.0, 1e-4);
  EXPECT_NEAR(s.contact_forces(1) / hand.contact_force(u(2)), 1.0, 1e-4);
  // the parallelogram's rotation θ = g·s (sensor 4) and the slider travel s (sensor 1; the hand
  // calculation leaves out the drive links' stretch in their hinge supports, 0.7 %)
  EXPECT_NEAR(s.sensor_readings(3) / (hand.g() * u(2) / hand.stiffness()), 1.0, 1e-3);
  EXPECT_NEAR(s.sensor_readings(0) / (u(2) / hand.stiffness()), 1.0, 1e-2);
}

TEST(ParallelJaw, NominalGraspDepartsFromTheHandCalculationOnlyByItsGeometry) {
  // at ū = 20 N the links turn 1.7°: the kinematic ratio changes by a few tenths of a percent
  const auto& e = example("parallel-jaw");
  const ParallelJaw hand;
  const double f = hand.contact_force(e.study.u_nominal(2));
  EXPECT_NEAR(e.blm.f_bar(0) / f, 1.0, 5e-3);
  EXPECT_NEAR(e.blm.L_f(0, 2) / (f / e.study.u_nominal(2)), 1.0, 1e-2);
}

TEST(ParallelJaw, BlmIsMirrorSymmetric) {
  // f(Mx, Du) = P f(x, u): the circles and the jaws swap under x ↦ −x
  const auto& b = example("parallel-jaw").blm;
  const fb::ParamMatrix M = fb::mirror_params({1, 0});
  const fb::ForceMatrix P = fb::mirror_contacts({1, 0});
  EXPECT_LT(relative(P * b.J_f * M, b.J_f), 1e-9);
  EXPECT_LT(relative(P * b.H_f * M, b.H_f), 1e-9);
  const Eigen::Matrix3d D = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  EXPECT_LT(relative(P * b.L_f * D, b.L_f), 1e-9);
  // the slider reading is symmetric, the drive-link forces swap
  EXPECT_LT((b.J_z.row(0) * M - b.J_z.row(0)).norm(), 1e-9 * b.J_z.row(0).norm());
  EXPECT_LT((b.J_z.row(1) * M - b.J_z.row(2)).norm(), 1e-9 * b.J_z.row(1).norm());
}

TEST(ParallelJaw, FrictionlessJawsCannotResistAVerticalPull) {
  // no contact normal has a vertical component: a vertical pull changes the contact forces only
  // through the jaws' arcs (second order), four orders below a sideways pull, where one jaw
  // unloads and the other takes the load
  const auto& e = example("parallel-jaw");
  EXPECT_LT(e.blm.L_f.col(1).cwiseAbs().maxCoeff(), 1e-3 * e.blm.L_f.col(0).cwiseAbs().maxCoeff());
  EXPECT_NEAR(e.blm.L_f(0, 0), -e.blm.L_f(1, 0), 1e-9);
  const auto prior = e.study.prior();
  const auto x = fb::solve_control(e.blm, prior.mean, prior.cov, fb::Direction::x, e.study.control_options());
  ASSERT_EQ(x.status, fb::ControlStatus::feasible);
  // the control law's vertical "limit" is then set by that second-order term alone: thousands of
  // times the sideways one, which is why the example ranks its sensors along x
  const auto y = fb::solve_control(e.blm, prior.mean, prior.cov, fb::Direction::y, e.study.control_options());
  EXPECT_GT(y.external_force, 1e3 * x.external_force);
}

// ---------------------------------------------------------------- the thesis gripper, described

namespace {

double norm_relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

/// The embedded default with its BLM regenerated from flexgrip's reconstruction of the gripper.
const fb::BlmModel& default_regenerated() {
  static const fb::BlmModel b = [] {
    const auto s = flexgrip::study::load_study("");
    const auto m = fs::frictionless(fs::gripper_mechanism(s));
    return fs::linearise_nominal(s, m, fs::nominal_grasp(s, m));
  }();
  return b;
}

const fb::BlmModel& described_regenerated() {
  static const fb::BlmModel b = [] {
    const auto s = flexgrip::study::load_study(std::string(FLEXGRIP_EXAMPLES) + "/thesis.toml");
    const auto m = fs::frictionless(fs::gripper_mechanism(s));
    return fs::linearise_nominal(s, m, fs::nominal_grasp(s, m));
  }();
  return b;
}

}  // namespace

TEST(ThesisExample, IsTheDefaultStudyWithItsLinkageSpelledOut) {
  const auto d = flexgrip::study::load_study("");
  const auto t = flexgrip::study::load_study(std::string(FLEXGRIP_EXAMPLES) + "/thesis.toml");
  ASSERT_TRUE(t.mechanism.has_value());
  EXPECT_EQ(t.hinges.size(), d.hinges.size());
  EXPECT_EQ(t.x_bar, d.x_bar);
  EXPECT_EQ(t.u_nominal, d.u_nominal);
  ASSERT_EQ(t.sensors.size(), d.sensors.size());
  for (std::size_t i = 0; i < d.sensors.size(); ++i) {
    EXPECT_EQ(t.sensors[i].id, d.sensors[i].id);  // named in the example: the name gives the thesis number
    EXPECT_EQ(t.sensors[i].sigma, d.sensors[i].sigma);
    EXPECT_EQ(t.sensors[i].name, d.sensors[i].name);
  }
}

TEST(ThesisExample, GivesTheDefaultsMatricesToOnePartInABillion) {
  const auto& a = described_regenerated();
  const auto& b = default_regenerated();
  EXPECT_LT(norm_relative(a.f_bar, b.f_bar), 1e-9);
  EXPECT_LT(norm_relative(a.J_f, b.J_f), 1e-9);
  EXPECT_LT(norm_relative(a.H_f, b.H_f), 1e-9);
  EXPECT_LT(norm_relative(a.L_f, b.L_f), 1e-9);
  EXPECT_LT(norm_relative(a.s_bar, b.s_bar), 1e-9);
  EXPECT_LT(norm_relative(a.J_z, b.J_z), 1e-9);
}

TEST(ThesisExample, GivesTheDefaultsSensorTablesAndControlOptima) {
  const auto d = flexgrip::study::load_study("");
  const auto& a = described_regenerated();
  const auto& b = default_regenerated();
  auto o = d.selection_options();
  o.monte_carlo.samples = 0;
  const fb::MonteCarloSamples none;
  // Tables VII/VIII analogues: the force uncertainty of every subset; Table III: the optima
  for (const std::vector<int>& ids : {std::vector<int>{}, {10}, {2, 8, 10}, {8, 9, 10}, {5, 7, 10}, {1, 4, 6}}) {
    const auto ea = fb::evaluate_subset(a, d.prior(), d.sensors, ids, none, o);
    const auto eb = fb::evaluate_subset(b, d.prior(), d.sensors, ids, none, o);
    EXPECT_LT(norm_relative(ea.eigenvalues_nominal, eb.eigenvalues_nominal), 1e-9);
    ASSERT_EQ(ea.control_y.status, eb.control_y.status);
    EXPECT_NEAR(ea.control_y.external_force, eb.control_y.external_force, 1e-9 * std::abs(eb.control_y.external_force) + 1e-12);
    EXPECT_NEAR(ea.control_y.actuator_force, eb.control_y.actuator_force, 1e-9 * std::abs(eb.control_y.actuator_force) + 1e-12);
    EXPECT_NEAR(ea.control_x.external_force, eb.control_x.external_force, 1e-9 * std::abs(eb.control_x.external_force) + 1e-12);
  }
}

// ---------------------------------------------------------------- finger against a thumb

TEST(Thumb, OneFingerTakesTheWholeActuatorForceAgainstARigidThumb) {
  // the thumb does not move, so it has no mirror image: its contacts carry what the finger
  // pushes, and at half the actuator force per finger the finger's grasp is the thesis's own
  const auto& t = example("thumb");
  ASSERT_EQ(t.blm.contact_count(), 5);
  EXPECT_EQ(t.blm.contact_name(2), "thumb lower");
  // the finger's contacts respond to the actuator, the thumb's too (through the object), the
  // palm less: every entry of L_f's actuator column is positive
  for (int i = 0; i < 5; ++i) EXPECT_GT(t.blm.L_f(i, 2), 0.0) << t.blm.contact_name(i);
  // asymmetric: the thumb's lower face carries more than the finger's proximal phalanx
  EXPECT_GT(t.blm.f_bar(2), t.blm.f_bar(0));
  // a finger of the thesis gripper at 20 N carries the same load as this one finger at 10 N only
  // if the other finger were rigid: the thesis's proximal force lies within 25 % of this one
  const auto& d = default_regenerated();
  EXPECT_NEAR(t.blm.f_bar(0) / d.f_bar(0), 1.0, 0.25);
}

// ---------------------------------------------------------------- three phalanges per finger

TEST(ThreePhalanx, SevenContactsSevenCirclesAndAMirrorSymmetricBlm) {
  const auto& e = example("three-phalanx");
  const auto& b = e.blm;
  ASSERT_EQ(b.contact_count(), 7);
  ASSERT_EQ(b.param_count(), 16);                                               // x_o, y_o and seven circles
  for (int i = 0; i < 7; ++i) EXPECT_GT(b.f_bar(i), 0.1) << b.contact_name(i);  // every contact engaged at ū
  // left phalanges 1-3 ↔ right 4-6, the palm (7) on the plane of symmetry
  const std::vector<int> partner{3, 4, 5, 0, 1, 2, 6};
  const fb::ParamMatrix M = fb::mirror_params(partner);
  const fb::ForceMatrix P = fb::mirror_contacts(partner);
  EXPECT_LT(relative(P * b.J_f * M, b.J_f), 1e-9);
  EXPECT_LT(relative(P * b.H_f * M, b.H_f), 1e-9);
  const Eigen::Matrix3d D = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  EXPECT_LT(relative(P * b.L_f * D, b.L_f), 1e-9);
  // sensors: the slider and the palm stay, the drive links swap, the middle joints swap and turn sign
  EXPECT_LT((b.J_z.row(0) * M - b.J_z.row(0)).norm(), 1e-9 * b.J_z.row(0).norm());
  EXPECT_LT((b.J_z.row(6) * M - b.J_z.row(6)).norm(), 1e-9 * b.J_z.row(6).norm());
  EXPECT_LT((b.J_z.row(1) * M - b.J_z.row(2)).norm(), 1e-9 * b.J_z.row(1).norm());
  EXPECT_LT((b.J_z.row(3) * M + b.J_z.row(5)).norm(), 1e-9 * b.J_z.row(3).norm());
}

TEST(ThreePhalanx, ThePassivePhalangesWrapTheObjectThroughTheirPreload) {
  // at f_a = 0 the pre-bent middle and distal joints alone hold the object: their contacts carry
  // force while the proximal phalanges, driven only by the actuator, carry less than at ū
  const auto& e = example("three-phalanx");
  fb::InputVector u = e.study.u_nominal;
  u(2) = 0.0;
  const auto rest = fr::solve_equilibrium(e.mechanism, e.study.x_bar, u, &e.nominal, &e.study.x_bar, &e.study.u_nominal);
  ASSERT_TRUE(rest.converged) << rest.message;
  EXPECT_GT(rest.contact_forces(2), 0.1);  // left distal
  EXPECT_LT(rest.contact_forces(0), e.nominal.contact_forces(0));
  // and the actuator loads the proximal phalanx most directly
  EXPECT_GT(e.blm.L_f(0, 2), 0.0);
}

// ---------------------------------------------------------------- strain gauges on the leaves

TEST(Gauges, TwentyEightGaugesReadMirrorImagesOnTheTwoFingers) {
  const auto& e = example("gauges");
  const auto& b = e.blm;
  ASSERT_EQ(b.sensor_count(), 38);
  const fb::ParamMatrix M = fb::mirror_params();
  // rows 11..24 are the left hinges' gauges, 25..38 the right ones' mirror images: a strain maps
  // to itself under the mirror, so J_s(right) = J_s(left)·M and s̄ is equal
  for (int k = 0; k < 14; ++k) {
    const Eigen::RowVectorXd left = b.J_z.row(10 + k), right = b.J_z.row(24 + k);
    EXPECT_LT((left * M - right).norm(), 1e-8 * left.norm()) << b.sensor_name(10 + k);
    EXPECT_NEAR(b.s_bar(10 + k), b.s_bar(24 + k), 1e-9 * std::abs(b.s_bar(10 + k))) << b.sensor_name(10 + k);
  }
  // the nominal grasp bends the base hinges' leaves by several thousand microstrain
  EXPECT_GT(std::abs(b.s_bar(10)), 1e-3);
}

TEST(Gauges, SelectionAmongThirtyEightCandidatesIsNoWorseThanAmongTheTenAndAGaugeHelpsSideways) {
  const auto& e = example("gauges");
  auto o = e.study.selection_options();
  o.monte_carlo.samples = 0;
  std::vector<fb::SensorCandidate> originals(e.study.sensors.begin(), e.study.sensors.begin() + 10);
  const auto ten = fb::evaluate_all_subsets(e.blm, e.study.prior(), originals, o);
  const auto all = fb::evaluate_all_subsets(e.blm, e.study.prior(), e.study.sensors, o);
  EXPECT_EQ(all.size(), 1u + 38u + 703u);
  ASSERT_EQ(all.front().control_y.status, fb::ControlStatus::feasible);
  EXPECT_GE(all.front().control_y.external_force, ten.front().control_y.external_force);
  // vertically the best pair is still the slider and the palm (a gauge with the palm comes 1 %
  // behind; with the old load dependence's fictitious tension a gauge seemed to win); sideways a
  // gauge with the palm beats every pair of the ten
  EXPECT_EQ(all.front().sensors, (std::vector<int>{2, 10}));
  const auto best_x = [](const auto& subsets) {
    const fb::SubsetEvaluation* best = nullptr;
    for (const auto& r : subsets)
      if (r.sensors.size() <= 2 && r.control_x.status == fb::ControlStatus::feasible &&
          (!best || r.control_x.external_force > best->control_x.external_force))
        best = &r;
    return best;
  };
  const auto* sideways = best_x(all);
  const auto* sideways_ten = best_x(ten);
  ASSERT_TRUE(sideways && sideways_ten);
  EXPECT_TRUE(std::any_of(sideways->sensors.begin(), sideways->sensors.end(), [](int id) { return id > 10; }));
  EXPECT_GT(sideways->control_x.external_force, sideways_ten->control_x.external_force * (1 + 1e-3));
  const auto greedy = fb::greedy_selection(e.blm, e.study.prior(), e.study.sensors, 5, o);
  ASSERT_EQ(greedy.size(), 5u);
  for (std::size_t k = 1; k < greedy.size(); ++k)  // adding a sensor never loses pull-out force
    EXPECT_GE(greedy[k].control_y.external_force, greedy[k - 1].control_y.external_force - 1e-9);
}

// ---------------------------------------------------------------- a second actuator

TEST(MoreActuators, ASecondActuatorIsAFourthInputWithItsOwnColumnOfLf) {
  // the parallel jaw with a second actuator pushing the left jaw inward: u = (f_ex, f_ey, f_a, u_4)
  std::string text = example_text("parallel-jaw");
  replace_once(text, "[[mechanism.guides]]",
               "[[mechanism.actuators]]\nname = \"left jaw push\"\nbody = \"left jaw\"\ndirection = [1, 0]\n\n[[mechanism.guides]]");
  replace_once(text, "nominal = { unit = \"N\", values = [0, 0, 20] }", "nominal = { unit = \"N\", values = [0, 0, 20, 1] }");
  const auto two = example_of(flexgrip::study::parse_study(text, "two-actuators.toml"));
  const auto& [s, m, nominal, b] = *two;
  ASSERT_EQ(m.input_count(), 4);
  ASSERT_EQ(b.L_f.cols(), 4);
  EXPECT_EQ(b.input_name(3), "left jaw push");
  // the push closes the left jaw on the object and, through it, loads the right jaw too
  fb::InputVector up = s.u_nominal, um = s.u_nominal;
  up(3) += 0.01;
  um(3) -= 0.01;
  const auto ep = fr::solve_equilibrium(m, s.x_bar, up, &nominal, nullptr, nullptr, tight());
  const auto em = fr::solve_equilibrium(m, s.x_bar, um, &nominal, nullptr, nullptr, tight());
  const Eigen::VectorXd fd = (ep.contact_forces - em.contact_forces) / 0.02;
  EXPECT_LT((b.L_f.col(3) - fd).norm(), 1e-4 * fd.norm());
  EXPECT_GT(b.L_f(0, 3), 0.0);
  // an asymmetric push breaks the mirror symmetry of the forces only through u_4
  EXPECT_NE(b.L_f(0, 3), b.L_f(1, 3));
}

// ---------------------------------------------------------------- x as the circles' coordinates

TEST(NoReferencePoint, XAsTheCirclesCoordinatesGivesTheSameGripperWithoutTheReferenceColumns) {
  // the parallel jaw with x = (x_1, y_1, x_2, y_2), the circles' centres themselves (2·n
  // parameters): the object turns about its body's origin, which is where the reference point sat
  std::string text = example_text("parallel-jaw");
  replace_once(text, "x_bar = { unit = \"mm\", values = [0, -100, -15, 0, 15, 0] }",
               "reference_point = false\nx_bar = { unit = \"mm\", values = [-15, -100, 15, -100] }");
  const auto circles = example_of(flexgrip::study::parse_study(text, "circles.toml"));
  const auto& [s, m, nominal, b] = *circles;
  ASSERT_EQ(m.param_count(), 4);
  const auto& r = example("parallel-jaw").blm;
  EXPECT_EQ(b.param_name(0), "x_1");
  EXPECT_LT(relative(b.f_bar, r.f_bar), 1e-9);
  // a circle's centre moves as its offset does with the reference point held
  EXPECT_LT(relative(b.J_f, r.J_f.rightCols(4)), 1e-8);
  EXPECT_LT(relative(b.L_f, r.L_f), 1e-9);
  EXPECT_LT(relative(b.J_z, r.J_z.rightCols(4)), 1e-8);
  const fb::ParamMatrix M = fb::mirror_params({1, 0}, false);
  const fb::ForceMatrix P = fb::mirror_contacts({1, 0});
  EXPECT_LT(relative(P * b.J_f * M, b.J_f), 1e-9);
}

// Every shipped example with TFCH hinges as a whole-gripper continuum (issue 35): it solves at
// its nominal grasp from the PRBM's, the object balances to 1e-8 of the actuator force, and the
// PRBM's contact forces are within 2 % of the continuum's. A strain gauge reads its leaf's own
// field there: the fit in (θ, N) the PRBM reads lacks the hinge's shear, which dominates a
// gauge on a hinge that hardly turns (examples/gauges.toml's slider–link, −1.5°, −21 %); the
// gauges on the hinges that turn most (base–proximal, base–crank, link–crank, 16–18°) agree to
// 2 %.
class TfchExample : public ::testing::TestWithParam<std::string> {};

TEST_P(TfchExample, SolvesAsAContinuumThatBalancesAndThePrbmIsWithinTwoPercent) {
  const auto& e = example(GetParam());
  std::vector<fr::ContinuumHingeDesign> designs;
  for (const auto& h : e.study.hinges) designs.push_back({h, 1.0});
  fr::ContinuumGripper<2> g(e.mechanism, designs, fs::material_law(e.study.material));
  ASSERT_FALSE(g.fem_hinges().empty());
  const auto c = g.solve(e.study.x_bar, e.study.u_nominal, e.nominal.q);
  ASSERT_TRUE(c.equilibrium.converged) << c.equilibrium.message;
  Eigen::VectorXd G;
  fr::energy_derivatives(e.mechanism, c.equilibrium.q, e.study.x_bar, e.study.u_nominal, G, nullptr);  // the object's rows: no hinge
  EXPECT_LT(G.segment<2>(3 * (e.mechanism.object - 1)).norm(), 1e-8 * e.study.u_nominal(fr::actuator_input));
  const Eigen::VectorXd& f = c.equilibrium.contact_forces;
  for (Eigen::Index k = 0; k < f.size(); ++k) EXPECT_LT(std::abs(e.nominal.contact_forces(k) - f(k)), 0.02 * f(k)) << "contact " << k;
  for (std::size_t s = 0; s < e.mechanism.sensors.size(); ++s) {
    const auto& sensor = e.mechanism.sensors[s];
    if (sensor.kind != fr::SensorKind::strain_gauge) continue;
    const double angle = std::abs(fr::hinge_state(e.mechanism, e.nominal.q, sensor.index).second -
                                  e.mechanism.hinges[static_cast<std::size_t>(sensor.index)].neutral);
    const auto i = static_cast<Eigen::Index>(s);
    if (angle > 0.25) {  // rad: the hinges that turn 15° or more
      EXPECT_LT(std::abs(e.nominal.sensor_readings(i) - c.equilibrium.sensor_readings(i)),
                0.02 * std::abs(c.equilibrium.sensor_readings(i)))
          << sensor.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, TfchExample, ::testing::Values("thesis", "thumb", "gauges"));
