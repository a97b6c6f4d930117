// The figures of `flexgrip render` (OSMesa) against golden images, and what they show against the
// numbers behind them. FLEXGRIP_UPDATE_GOLDEN=1 rewrites the goldens (scripts/update-golden.sh).
#include "tests/app/cli_support.hpp"
#include "viz/png_image.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace fv = flexgrip::viz;
using namespace flexgrip::test;

namespace {

/// Renders with `args` into a small PNG and compares it with tests/viz/data/`name`.png: at most
/// 1 % of the channels may differ by more than 24 levels (anti-aliasing, Mesa's rounding).
void expect_golden(const std::string& name, const std::string& args, std::string& printed) {
  const fs::path out = temp_path(name + ".png");
  const auto r = run("--quiet render " + args + " --width 320 --height 240 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  printed = r.out;
  const auto img = fv::read_png(out.string());
  const std::string golden = std::string(FLEXGRIP_TEST_SOURCE) + "/viz/data/" + name + ".png";
  if (std::getenv("FLEXGRIP_UPDATE_GOLDEN")) {
    fv::write_png(golden, img);
    GTEST_SKIP() << "wrote " << golden;
  }
  const auto ref = fv::read_png(golden);
  ASSERT_EQ(ref.width, img.width);
  ASSERT_EQ(ref.height, img.height);
  int off = 0;
  for (std::size_t i = 0; i < img.rgb.size(); ++i) off += std::abs(static_cast<int>(img.rgb[i]) - static_cast<int>(ref.rgb[i])) > 24;
  EXPECT_LE(off, static_cast<int>(img.rgb.size() / 100)) << name << ": channels differing by more than 24 levels";
}

}  // namespace

TEST(Figures, TheGripperRenderShowsThePrbmsGraspAndMatchesItsGolden) {
  std::string printed;
  expect_golden("golden_gripper", "gripper --camera axis", printed);
  // the arrows' forces are the PRBM's contact forces at the same grasp
  const auto p = run("--quiet --json prbm --u \"0,0,20 N\"");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto forces = nlohmann::json::parse(p.out)["contact_forces"];
  std::string expected = "contact forces ";
  for (std::size_t i = 0; i < forces.size(); ++i) {
    char f[32];
    std::snprintf(f, sizeof f, "%.2f", forces[i].get<double>());
    expected += f + std::string(i + 1 < forces.size() ? ", " : " N");
  }
  EXPECT_NE(printed.find(expected), std::string::npos) << printed << " vs " << expected;
}

TEST(Figures, TheHingeRenderDrawsItsBlocksAxisAngleAndScaleAndMatchesItsGolden) {
  std::string printed;
  expect_golden("golden_hinge", "hinge --id 3 --angle 20deg --camera axis --no-ghost", printed);
  EXPECT_NE(printed.find("hinge 3 at 20 deg"), std::string::npos) << printed;
}

TEST(Figures, TheSchematicDrawsTheApplesOutlineAndClearLabelsAndMatchesItsGolden) {
  std::string printed;
  expect_golden("golden_schematic", "gripper --style schematic", printed);
  EXPECT_NE(printed.find("contact forces "), std::string::npos) << printed;
}
