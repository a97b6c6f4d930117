#include "mesh/hinge_geometry.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace fm = flexgrip::mesh;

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
  auto message = [](fm::HingeGeometry h) {
    try {
      h.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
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
