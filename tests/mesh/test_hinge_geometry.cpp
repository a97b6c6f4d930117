#include "mesh/hinge_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace fm = flexgrip::mesh;

namespace {

/// What validate() says of `h`: its refusal, or "accepted".
std::string message(const fm::HingeGeometry& h) {
  try {
    h.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(HingeGeometry, LeafWidthsShareTheHeightEquallyBetweenDirections) {
  fm::HingeGeometry h = fm::thesis_hinges()[0];
  h.leaf_gap = 1e-3;
  EXPECT_DOUBLE_EQ(h.middle_leaf_width() + 2 * h.outer_leaf_width() + 2 * h.leaf_gap, h.height);
  EXPECT_DOUBLE_EQ(h.middle_leaf_width(), 2 * h.outer_leaf_width());
}

TEST(HingeGeometry, FormulaOfTableVI) {
  const auto h = fm::thesis_hinges()[0];  // L 20, h 30, t 0.9 mm
  EXPECT_NEAR(h.formula_stiffness(1.42e9), 1.42e9 * 0.03 * 0.9e-3 * 0.9e-3 * 0.9e-3 / (12 * 0.02), 1e-15);
}

TEST(HingeGeometry, RejectsGeometryThatCannotExist) {
  auto h = fm::thesis_hinges()[2];
  EXPECT_EQ(message(h), "accepted");
  h.thickness = 0;
  EXPECT_EQ(message(h), "hinges[3].thickness: 0 mm is not valid; must be a finite length > 0 mm");
  h = fm::thesis_hinges()[2];
  h.thickness = 5.5e-3;
  EXPECT_EQ(message(h), "hinges[3].thickness: 5.5 mm is not valid; a leaf must be thinner than a quarter of its length (5.5 mm)");
  h = fm::thesis_hinges()[2];
  h.leaf_gap = 20e-3;
  EXPECT_EQ(message(h), "hinges[3].gap: 20 mm is not valid; two gaps must leave room for the leaves: gap < height/2 (19.5 mm)");
  h = fm::thesis_hinges()[2];
  h.fillet_radius = 6e-3;
  EXPECT_EQ(message(h), "hinges[3].fillet_radius: 6 mm is not valid; must not exceed a quarter of the leaf length (5.5 mm)");
}

TEST(HingeGeometry, UnevenLeavesHaveTheirOwnThicknessAndAnEquivalentOne) {
  auto h = fm::thesis_hinges()[2];  // t 0.79 mm
  EXPECT_FALSE(h.uneven());
  EXPECT_EQ(h.equivalent_thickness(), h.thickness);
  h.leaf_offsets = {0.1e-3, -0.2e-3, 0.3e-3};
  EXPECT_TRUE(h.uneven());
  EXPECT_DOUBLE_EQ(h.leaf_thickness(1), 0.89e-3);
  EXPECT_DOUBLE_EQ(h.leaf_thickness(2), 0.59e-3);
  EXPECT_DOUBLE_EQ(h.leaf_thickness(3), 1.09e-3);
  // the middle leaf is half the width, each outer leaf a quarter
  const double t3 = 0.5 * std::pow(0.89e-3, 3) + 0.25 * std::pow(0.59e-3, 3) + 0.25 * std::pow(1.09e-3, 3);
  EXPECT_NEAR(h.equivalent_thickness(), std::cbrt(t3), 1e-18);
  EXPECT_NEAR(h.formula_stiffness(1.42e9), 1.42e9 * h.height * t3 / (12 * h.leaf_length), 1e-15);
}

TEST(HingeGeometry, RejectsALeafOffsetThatLeavesNoLeaf) {
  auto h = fm::thesis_hinges()[2];
  h.leaf_offsets = {0.0, -0.8e-3, 0.0};
  EXPECT_EQ(message(h),
            "hinges[3].leaf_offsets[2]: -0.8 mm is not valid; leaves leaf 2 -0.01 mm thick; expected an offset above -0.789 mm");
  h.leaf_offsets = {0.0, 0.0, 5e-3};
  EXPECT_EQ(message(h),
            "hinges[3].leaf_offsets[3]: 5 mm is not valid; makes leaf 3 5.79 mm thick, not thinner than a quarter of its length (5.5 mm)");
}
