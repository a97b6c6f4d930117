// Where a state leaves what the PRBM describes (reduction/model_limits.hpp): states built by hand
// whose distances and angles are known, and the thesis gripper's own grasp, which stays inside.
#include "reduction/model_limits.hpp"
#include "tests/reduction/thesis_prbm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fr = flexgrip::reduction;
namespace ts = flexgrip::test_support;

namespace {

/// A toggle linkage: a crank from the ground pivot at (0, 0) to (50, 5) mm, a link from there to
/// a slider pinned at (100, 0) mm that a guide keeps on the x axis. The middle joint turns
/// atan(0.1)·2 = 11.4° one way in this pose and the other way once pushed through its line.
fr::Mechanism toggle_linkage() {
  fr::Mechanism m;
  m.bodies = {{"ground", Eigen::Vector2d::Zero()},
              {"crank", Eigen::Vector2d::Zero()},
              {"link", Eigen::Vector2d(0.05, 0.005)},
              {"slider", Eigen::Vector2d(0.1, 0.0)}};
  m.hinges = {{"pivot", 0, 1, Eigen::Vector2d::Zero(), 0.0, {}, 0.0, Eigen::Vector2d::Zero()},
              {"knee", 1, 2, Eigen::Vector2d(0.05, 0.005), 0.0, {}, 0.0, Eigen::Vector2d::Zero()},
              {"pin", 2, 3, Eigen::Vector2d(0.1, 0.0), 0.0, {}, 0.0, Eigen::Vector2d::Zero()}};
  fr::Guide g;
  g.name = "rail";
  g.body_a = 0;
  g.body_b = 3;
  g.point = Eigen::Vector2d(0.1, 0.0);
  g.direction = Eigen::Vector2d::UnitX();
  m.guides = {g};
  m.slider = 3;
  m.object = 0;
  return m;
}

}  // namespace

TEST(ModelLimits, LinksPushedThroughTheirLineAreAToggleAndTheLinkageStaysWhole) {
  const fr::Mechanism m = toggle_linkage();
  const double a = 2.0 * std::atan(0.1);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(9);
  EXPECT_TRUE(fr::model_limits(m, q).empty());
  // the knee straight: on the line, not through it
  q(2) = -0.5 * a;
  q.segment<2>(3) = Eigen::Vector2d(0.05 * std::cos(-0.5 * a) - 0.005 * std::sin(-0.5 * a) - 0.05,
                                    0.05 * std::sin(-0.5 * a) + 0.005 * std::cos(-0.5 * a) - 0.005);
  q(5) = 0.5 * a;
  const auto straight = fr::model_limits(m, q);
  for (const auto& l : straight) EXPECT_NE(l.kind, fr::ModelLimit::Kind::toggle) << l.message;
  // through it: the crank turned by −a puts the knee at (50, −5) mm, the link turned by +a
  // reaches the slider's pin again
  q.setZero();
  q(2) = -a;
  q.segment<2>(3) = Eigen::Vector2d(0.0, -0.01);
  q(5) = a;
  const auto through = fr::model_limits(m, q);
  ASSERT_EQ(through.size(), 1u) << (through.empty() ? "" : through.front().message);
  EXPECT_EQ(through[0].kind, fr::ModelLimit::Kind::toggle);
  EXPECT_EQ(through[0].where, "knee");
  EXPECT_NEAR(through[0].value, a, 1e-12);
  EXPECT_EQ(through[0].message,
            "the links at hinge \"knee\" have passed through their straight line (toggle): they turned -11.4° in the unloaded pose "
            "and 11.4° now");
  // the slider pushed 60 mm, beyond half the linkage's 100 mm, and off the rail by 2 mm
  q.setZero();
  q.segment<2>(6) = Eigen::Vector2d(-0.06, 0.002);
  const auto far = fr::model_limits(m, q);
  bool travel = false, rail = false, pin = false;
  for (const auto& l : far) {
    if (l.kind == fr::ModelLimit::Kind::slider_travel) {
      travel = true;
      EXPECT_NEAR(l.value, std::hypot(0.06, 0.002), 1e-15);
    } else if (l.kind == fr::ModelLimit::Kind::guide_separation) {
      rail = true;
      EXPECT_NEAR(l.value, 0.002, 1e-15);
    } else if (l.kind == fr::ModelLimit::Kind::hinge_separation) {
      pin = l.where == "pin";
      EXPECT_NEAR(l.value, std::hypot(0.06, 0.002), 1e-15);
    }
  }
  EXPECT_TRUE(travel && rail && pin);
  // 40 mm along the rail is within: only the pin it tore from the link is said
  q.segment<2>(6) = Eigen::Vector2d(-0.04, 0.0);
  const auto near = fr::model_limits(m, q);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].kind, fr::ModelLimit::Kind::hinge_separation);
}

TEST(ModelLimits, TheThesisGripperStaysInsideItsModelAtItsGraspAndABodyTornOffIsSaid) {
  const auto& m = ts::gripper();
  const auto& e = ts::nominal();
  ASSERT_TRUE(e.converged);
  EXPECT_TRUE(fr::model_limits(m, e.q).empty());
  // the slider moved 2 mm sideways alone: each hinge it carries is pulled about 2 mm apart, and
  // its vertical guide pushed 2 mm off its line
  Eigen::VectorXd q = e.q;
  q(3 * (m.slider - 1)) += 2e-3;
  int torn = 0, pushed = 0;
  for (const auto& l : fr::model_limits(m, q)) {
    EXPECT_NEAR(l.value, 2e-3, 5e-5) << l.message;
    if (l.kind == fr::ModelLimit::Kind::guide_separation) {
      ++pushed;
      continue;
    }
    ASSERT_EQ(l.kind, fr::ModelLimit::Kind::hinge_separation) << l.message;
    const auto& h = m.hinges[static_cast<std::size_t>(m.hinge_index(l.where))];
    EXPECT_TRUE(h.body_a == m.slider || h.body_b == m.slider) << l.where;
    ++torn;
  }
  int carried = 0, guided = 0;
  for (const auto& h : m.hinges) carried += h.body_a == m.slider || h.body_b == m.slider;
  for (const auto& g : m.guides) guided += g.body_a == m.slider || g.body_b == m.slider;
  EXPECT_EQ(torn, carried);
  EXPECT_EQ(pushed, guided);
  EXPECT_GT(torn, 0);
}
