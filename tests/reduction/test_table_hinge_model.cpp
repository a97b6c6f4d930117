#include "reduction/table_hinge_model.hpp"

#include <gtest/gtest.h>

namespace fr = flexgrip::reduction;
namespace fm = flexgrip::mesh;

TEST(TableHingeModel, TableVIIsTheFormulaWithOneModulusInNewtonMetrePerRadian) {
  // thesis-notes §4: every Table VI entry is E h t³/(12 L) with E ≈ 1.42 GPa, spread 0.2 %
  const auto fit = fr::fit_modulus(fm::thesis_hinges(), fr::thesis_table_vi_models());
  EXPECT_NEAR(fit.youngs_modulus, 1.42e9, 0.005e9);
  EXPECT_LT(fit.max_relative_error, 0.004);  // the entries are printed to 3 digits
  // read as N·mm/deg, the same numbers would need E ≈ 82 MPa, twenty times below the datasheet
  auto as_nmm_per_deg = fr::thesis_table_vi_models();
  for (auto& m : as_nmm_per_deg) m.stiffness *= 1e-3 * 180.0 / 3.14159265358979323846;
  const auto wrong = fr::fit_modulus(fm::thesis_hinges(), as_nmm_per_deg);
  EXPECT_NEAR(wrong.youngs_modulus, 81.4e6, 0.5e6);
}

TEST(TableHingeModel, RejectsMismatchedLists) { EXPECT_THROW((void)fr::fit_modulus({}, {}), std::invalid_argument); }
