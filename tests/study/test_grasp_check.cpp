// The grasp check (study/grasp_check.hpp): the Kalman filter and the control law closed around
// the nonlinear PRBM of the thesis gripper.
#include "study/grasp_check.hpp"
#include "tests/reduction/thesis_prbm.hpp"

#include <gtest/gtest.h>

namespace fr = flexgrip::reduction;
namespace fb = flexgrip::blm;
namespace study = flexgrip::study;

using flexgrip::test_support::gripper;
using flexgrip::test_support::nominal;
using flexgrip::test_support::u_bar;
using flexgrip::test_support::x_bar;

TEST(GraspCheck, ControlLawHoldsTheObjectInTheNonlinearModel) {
  // closed loop: PRBM sensor readings + noise → Kalman estimate → control law → PRBM
  const auto b = fr::linearise(gripper(), x_bar(), u_bar(), nominal());
  const auto prior = fb::make_prior(b.x_bar, fb::ParamVector::Constant(b.x_bar.size(), 1e-3));
  study::GraspCheckOptions o;
  o.samples = 100;
  o.control.z_score = 2.576;  // Bonferroni: joint 95 % over the ten constraints
  const auto g = study::check_grasps(gripper(), b, nominal(), prior, fb::thesis_sensor_candidates(), o);
  EXPECT_EQ(g.samples, 100);
  EXPECT_EQ(g.failed, 0);
  EXPECT_EQ(g.infeasible, 0);
  EXPECT_GE(g.held, 95);
  EXPECT_LE(g.max_force, o.control.force_bound * 1.05);
  EXPECT_GT(g.mean_external_force, 1.0);  // and it allows a real pull-out force, N
}
