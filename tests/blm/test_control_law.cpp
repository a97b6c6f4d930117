#include "blm/control_law.hpp"
#include "blm/feasible_region.hpp"
#include "blm/sensor_selection.hpp"
#include "blm/thesis_dataset.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <set>
#include <stdexcept>

namespace fb = flexgrip::blm;

namespace {

struct Case {
  std::vector<int> sensors;
  fb::Direction direction;
};

fb::Posterior posterior(const fb::BlmModel& m, const std::vector<int>& ids) {
  const auto prior = fb::make_prior(m.x_bar, fb::ParamVector::Constant(m.x_bar.size(), fb::thesis_parameter_sigma));
  return fb::estimate_parameters(prior, fb::make_sensor_model(m, fb::thesis_sensor_candidates(), ids), Eigen::VectorXd());
}

/// max over a grid of actuator forces of the largest admissible external force
double grid_optimum(const fb::ControlProblem& p, const fb::ControlOptions& o, double step) {
  double best = -1.0;
  for (double fa = o.actuator_min; fa <= o.actuator_max; fa += step) best = std::max(best, p.max_external_force(fa));
  return best;
}

}  // namespace

class ControlAgainstGrid : public ::testing::TestWithParam<Case> {};

TEST_P(ControlAgainstGrid, ExactOptimumIsNeverBelowTheGridAndWithinItsStep) {
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, GetParam().sensors);
  const fb::ControlOptions opt;
  std::mt19937_64 gen(7);
  std::normal_distribution<double> n01;
  int feasible = 0;
  for (int trial = 0; trial < 4; ++trial) {
    // estimates away from x̄ as well as at it
    fb::ParamVector xh = post.mean;
    if (trial > 0)
      for (int i = 0; i < 12; ++i) xh(i) += 0.5e-3 * n01(gen);
    const fb::ControlProblem problem(model, xh, post.cov, GetParam().direction, opt);
    const auto r = problem.solve();
    const double step = 0.01;  // N
    const double grid = grid_optimum(problem, opt, step);
    if (r.status != fb::ControlStatus::feasible) {
      // infeasible: no actuator force of the grid admits the object at rest either
      EXPECT_LT(grid, 0.0) << "trial " << trial;
      continue;
    }
    ++feasible;
    EXPECT_GE(r.external_force, grid - 1e-9);
    // |d f_e / d f_a| ≤ max |c_j'|/|b_j| < 3 here, so the grid is within 3·step of the optimum
    EXPECT_LE(r.external_force - grid, 3.0 * step);
    // the optimum is admissible at rest and under the load, and a larger load is not
    EXPECT_GE(problem.worst_margin(r.actuator_force, 0.0), -1e-9);
    EXPECT_GE(problem.worst_margin(r.actuator_force, r.external_force), -1e-9);
    EXPECT_LT(problem.worst_margin(r.actuator_force, r.external_force + 1e-6), 0.0);
  }
  EXPECT_GT(feasible, 0) << "no trial was feasible: the comparison with the grid never ran";
}

INSTANTIATE_TEST_SUITE_P(Subsets, ControlAgainstGrid,
                         ::testing::Values(Case{{2, 8, 10}, fb::Direction::y}, Case{{2, 8, 10}, fb::Direction::x},
                                           Case{{10}, fb::Direction::y}, Case{{10}, fb::Direction::x}, Case{{8, 9, 10}, fb::Direction::y},
                                           Case{{2, 3, 10}, fb::Direction::x}, Case{{5, 7, 10}, fb::Direction::y}));

TEST(ControlLaw, InfeasibleViolationIsTheLeastOverTheActuatorRange) {
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, {});
  const fb::ControlOptions opt;
  const fb::ControlProblem problem(model, post.mean, post.cov, fb::Direction::y, opt);
  const auto r = problem.solve();
  ASSERT_EQ(r.status, fb::ControlStatus::infeasible);
  double least = 1e300;
  for (double fa = opt.actuator_min; fa <= opt.actuator_max; fa += 0.01) least = std::min(least, -problem.worst_margin(fa, 0.0));
  EXPECT_LE(r.min_violation, least + 1e-12);
  EXPECT_GE(r.min_violation, least - 0.01);
  EXPECT_NEAR(-problem.worst_margin(r.actuator_force, 0.0), r.min_violation, 1e-9);
}

TEST(ControlLaw, KnownObjectIsTheLinearProgramSolvedAtItsVertices) {
  // With P = 0 and x̂ = x̄ every constraint is linear in (f_a, f_e): the optimum is a vertex
  // of the polygon {f̄ + L_a Δf_a + L_e f_e ∈ [0, f_bound]}, f_e ≥ 0, f_a in range.
  const auto model = fb::thesis_dataset();
  const fb::ControlOptions opt;
  for (auto dir : {fb::Direction::x, fb::Direction::y}) {
    const int axis = dir == fb::Direction::x ? 0 : 1;
    // lines a·fa + b·fe = c for every constraint boundary
    std::vector<Eigen::Vector3d> lines;
    for (int i = 0; i < 5; ++i) {
      const double la = model.L_f(i, 2), le = model.L_f(i, axis);
      const double f0 = model.f_bar(i) - la * model.u_bar(2);
      lines.emplace_back(la, le, -f0);                   // f = 0
      lines.emplace_back(la, le, opt.force_bound - f0);  // f = f_bound
    }
    lines.emplace_back(0, 1, 0);  // f_e = 0
    lines.emplace_back(1, 0, opt.actuator_min);
    lines.emplace_back(1, 0, opt.actuator_max);
    auto admissible = [&](double fa, double fe) {
      if (fe < -1e-9 || fa < opt.actuator_min - 1e-9 || fa > opt.actuator_max + 1e-9) return false;
      for (double load : {0.0, fe})
        for (int i = 0; i < 5; ++i) {
          const double f = model.f_bar(i) + model.L_f(i, 2) * (fa - model.u_bar(2)) + model.L_f(i, axis) * load;
          if (f < -1e-9 || f > opt.force_bound + 1e-9) return false;
        }
      return true;
    };
    double best = -1;
    for (std::size_t p = 0; p < lines.size(); ++p)
      for (std::size_t q = p + 1; q < lines.size(); ++q) {
        const double det = lines[p](0) * lines[q](1) - lines[p](1) * lines[q](0);
        if (std::abs(det) < 1e-14) continue;
        const double fa = (lines[p](2) * lines[q](1) - lines[p](1) * lines[q](2)) / det;
        const double fe = (lines[p](0) * lines[q](2) - lines[p](2) * lines[q](0)) / det;
        if (admissible(fa, fe)) best = std::max(best, fe);
      }
    const auto r = fb::solve_control(model, model.x_bar, fb::ParamMatrix::Zero(12, 12), dir, opt);
    ASSERT_EQ(r.status, fb::ControlStatus::feasible);
    EXPECT_NEAR(r.external_force, best, 1e-9) << fb::to_string(dir);
  }
}

TEST(ControlLaw, NoLoadOnAnyContactIsUnbounded) {
  auto model = fb::thesis_dataset();
  model.L_f.col(1).setZero();
  const auto r = fb::solve_control(model, model.x_bar, fb::ParamMatrix::Zero(12, 12), fb::Direction::y, {});
  EXPECT_EQ(r.status, fb::ControlStatus::unbounded);
}

TEST(ControlLaw, ActuatorLimitIsReportedWhenItBinds) {
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, {2, 8, 10});
  fb::ControlOptions opt;
  opt.actuator_max = 30.0;  // below the free optimum of 37.1 N
  const auto r = fb::solve_control(model, post.mean, post.cov, fb::Direction::y, opt);
  ASSERT_EQ(r.status, fb::ControlStatus::feasible);
  EXPECT_TRUE(r.at_actuator_limit);
  EXPECT_NEAR(r.actuator_force, 30.0, 1e-9);
}

TEST(ControlLaw, MirroredEstimateMirrorsTheVerticalOptimum) {
  // the vertical axis is the symmetry axis: an object and its mirror image get the same f_e,y
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, {2, 8, 10});
  fb::ParamVector xh = post.mean;
  xh(2) += 0.4e-3;
  xh(5) -= 0.3e-3;
  const fb::ParamMatrix M = fb::mirror_params();
  // an exactly symmetric model: the thesis matrices averaged with their mirror image
  fb::BlmModel sym = model;
  const fb::ForceMatrix C = fb::mirror_contacts();
  sym.J_f = 0.5 * (model.J_f + C * model.J_f * M);
  sym.H_f = 0.5 * (model.H_f + C * model.H_f * M);
  sym.f_bar = 0.5 * (model.f_bar + C * model.f_bar);
  const auto a = fb::solve_control(sym, xh, post.cov, fb::Direction::y, {});
  const fb::ParamVector xm = M * (xh - sym.x_bar) + sym.x_bar;
  const auto b = fb::solve_control(sym, xm, M * post.cov * M, fb::Direction::y, {});
  ASSERT_EQ(a.status, fb::ControlStatus::feasible);
  EXPECT_NEAR(a.external_force, b.external_force, 1e-10);
  EXPECT_NEAR(a.actuator_force, b.actuator_force, 1e-7);
}

TEST(ControlLaw, RejectsAnEmptyActuatorRange) {
  const auto model = fb::thesis_dataset();
  fb::ControlOptions opt;
  opt.actuator_min = 50;
  opt.actuator_max = 40;
  try {
    (void)fb::solve_control(model, model.x_bar, fb::ParamMatrix::Zero(12, 12), fb::Direction::y, opt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "inputs.actuator_range: [50, 40] N is not valid; expected 0 <= min < max, finite");
  }
}

namespace {

/// The optimum's rate along a change of the problem, by optimum_rate and by central differences
/// of solve() on the problems at ±Δ (its f_e and f_a).
struct Rates {
  std::pair<double, double> envelope, solved;
  fb::ControlResult optimum;
};
Rates rates(const fb::BlmModel& m, const fb::ParamMatrix& P, const fb::ControlOptions& o,
            const std::function<void(fb::BlmModel&, fb::ControlOptions&, double)>& move, double delta) {
  fb::BlmModel lo = m, hi = m;
  fb::ControlOptions olo = o, ohi = o;
  move(lo, olo, -delta);
  move(hi, ohi, delta);
  const fb::ControlProblem p(m, m.x_bar, P, fb::Direction::y, o), pl(lo, lo.x_bar, P, fb::Direction::y, olo),
      ph(hi, hi.x_bar, P, fb::Direction::y, ohi);
  Rates r;
  r.optimum = p.solve();
  r.envelope = p.optimum_rate(r.optimum, pl, ph, delta);
  const auto sl = pl.solve(), sh = ph.solve();
  r.solved = {(sh.external_force - sl.external_force) / (2 * delta), (sh.actuator_force - sl.actuator_force) / (2 * delta)};
  return r;
}

}  // namespace

TEST(ControlLaw, TheOptimumMovesAsTheEnvelopeTheoremSaysThroughItsActiveConstraints) {
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, {2, 8, 10});
  const fb::ControlOptions o;
  // every BLM matrix scaled: the thesis case-3 optimum has one active constraint (f5 lower) at
  // an interior maximum; f_e moves by the constraint's rate, f_a by its slope's
  const auto scale = [](fb::BlmModel& m, fb::ControlOptions&, double d) {
    m.f_bar *= 1.0 + d;
    m.J_f *= 1.0 + 0.5 * d;
    m.H_f *= 1.0 - d;
    m.L_f *= 1.0 + 2.0 * d;
  };
  const Rates a = rates(model, post.cov, o, scale, 1e-5);
  ASSERT_EQ(a.optimum.status, fb::ControlStatus::feasible);
  ASSERT_FALSE(a.optimum.at_actuator_limit);
  EXPECT_GT(std::abs(a.solved.first), 1e-1);
  EXPECT_GT(std::abs(a.solved.second), 1e-1);
  EXPECT_NEAR(a.envelope.first, a.solved.first, 1e-6 * std::abs(a.solved.first));
  EXPECT_NEAR(a.envelope.second, a.solved.second, 1e-4 * std::abs(a.solved.second));
  // a smaller actuator range puts the optimum on its limit, which then moves with the range
  fb::ControlOptions limited = o;
  limited.actuator_max = 25.0;
  const auto range = [](fb::BlmModel& m, fb::ControlOptions& op, double d) {
    m.f_bar *= 1.0 + d;
    op.actuator_max += 10.0 * d;
  };
  const Rates b = rates(model, post.cov, limited, range, 1e-5);
  ASSERT_TRUE(b.optimum.at_actuator_limit);
  EXPECT_NEAR(b.envelope.first, b.solved.first, 1e-6 * std::abs(b.solved.first));
  EXPECT_NEAR(b.envelope.second, 10.0, 1e-9);
  EXPECT_NEAR(b.solved.second, 10.0, 1e-6);
}

TEST(ControlLaw, TwoCrossingConstraintsMoveTheOptimumAlongTheirCrossing) {
  const auto model = fb::thesis_dataset();
  const auto post = posterior(model, {2, 8, 10});
  // a lower crush bound brings an upper constraint down onto the binding lower one: the first
  // bound (in 0.05 N steps below the apple's) where two constraints cross at the optimum
  fb::ControlOptions o;
  bool crossing = false;
  for (double bound = 15.35; bound > 5.0 && !crossing; bound -= 0.05) {
    o.force_bound = bound;
    const auto r = fb::solve_control(model, model.x_bar, post.cov, fb::Direction::y, o);
    crossing = r.status == fb::ControlStatus::feasible && r.active.size() == 2 && !r.at_actuator_limit;
  }
  ASSERT_TRUE(crossing) << "no crush bound gives two active constraints";
  const auto move = [](fb::BlmModel& m, fb::ControlOptions& op, double d) {
    m.J_f *= 1.0 + d;
    m.f_bar(0) += d;
    op.force_bound += 0.5 * d;
  };
  const Rates r = rates(model, post.cov, o, move, 1e-6);
  EXPECT_EQ(r.optimum.active.size(), 2u);
  EXPECT_GT(std::abs(r.solved.first), 1e-2);  // both move: the check can fail
  EXPECT_GT(std::abs(r.solved.second), 1e-2);
  EXPECT_NEAR(r.envelope.first, r.solved.first, 1e-4 * std::abs(r.solved.first));
  EXPECT_NEAR(r.envelope.second, r.solved.second, 1e-4 * std::abs(r.solved.second));
}

TEST(FeasibleRegion, EachLineIsWhereItsConstraintsCloseAndTheSymmetricFingersShareOne) {
  // thesis Fig. 6 with sensors 2, 8, 10: along every bound line each of its constraints has zero
  // margin; the envelope is the largest admissible f_e; the left and right fingers' constraints
  // (contacts 1 and 3, 2 and 4 of the symmetric gripper) give one line each, named by both
  const auto model = fb::thesis_dataset();
  const fb::ControlOptions o;
  const fb::ControlProblem cp(model, model.x_bar, posterior(model, {2, 8, 10}).cov, fb::Direction::y, o);
  const auto r = fb::feasible_region(cp, 5.0, 60.0);
  ASSERT_FALSE(r.fa.empty());
  for (std::size_t i = 0; i < r.fa.size(); ++i) EXPECT_DOUBLE_EQ(r.fe[i], cp.max_external_force(r.fa[i]));
  int lines = 0;
  for (const auto& b : r.bounds)
    for (const int j : b.constraints)
      for (std::size_t i = 0; i < b.fa.size(); ++i, ++lines) EXPECT_NEAR(cp.margin(j, b.fa[i], b.fe[i]), 0.0, 1e-9) << j;
  EXPECT_GT(lines, 100);
  std::set<std::vector<int>> walls;
  for (const auto& w : r.walls) {
    walls.insert(w.constraints);
    for (const int j : w.constraints) EXPECT_NEAR(cp.margin(j, w.fa, 0.0), 0.0, 0.3) << j;  // within one 0.275 N step of f_a
  }
  EXPECT_TRUE(walls.count({1, 5})) << "contacts 1 and 3's upper bounds";
  EXPECT_TRUE(walls.count({2, 6})) << "contacts 2 and 4's lower bounds";
  // the optimum lies on the envelope where it ends
  const auto opt = cp.solve();
  EXPECT_NEAR(opt.external_force, cp.max_external_force(opt.actuator_force), 1e-9);
}
