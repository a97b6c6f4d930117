// Study files: units, defaults, datasets, YAML, keyed edits and measured curves, and the one-line
// messages for bad input, on the study library alone.
#include "blm/thesis_dataset.hpp"
#include "study/dataset_file.hpp"
#include "study/input_file.hpp"
#include "study/study_document.hpp"
#include "study/study_file.hpp"
#include "study/units.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <numbers>
#include <regex>
#include <string>

namespace st = flexgrip::study;
namespace fb = flexgrip::blm;

namespace {

std::string error_of(const std::string& text) {
  try {
    (void)st::parse_study(text, "s.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

/// The default study with one line replaced (the first line that starts with `key`), or a
/// line added after `[section]` when `key` is not found.
std::string edited(const std::string& key, const std::string& line) {
  std::string s(st::default_study_text());
  const std::string escaped = std::regex_replace(key, std::regex(R"([\[\]\\.^$|()*+?{}])"), R"(\$&)");
  const std::regex re("\n" + escaped + "[^\n]*");
  if (std::regex_search(s, re)) return std::regex_replace(s, re, "\n" + line, std::regex_constants::format_first_only);
  return s + "\n" + line + "\n";
}

}  // namespace

TEST(Units, ConvertToSi) {
  EXPECT_DOUBLE_EQ(st::parse_quantity("1.5 mm", st::Dimension::length, "f"), 1.5e-3);
  EXPECT_DOUBLE_EQ(st::parse_quantity("20N", st::Dimension::force, "f"), 20.0);
  EXPECT_DOUBLE_EQ(st::parse_quantity(" 180 deg ", st::Dimension::angle, "f"), std::numbers::pi);
  EXPECT_DOUBLE_EQ(st::parse_quantity("1.42 GPa", st::Dimension::pressure, "f"), 1.42e9);
  EXPECT_DOUBLE_EQ(st::parse_quantity("-3e-2 m", st::Dimension::length, "f"), -0.03);
  EXPECT_DOUBLE_EQ(st::parse_quantity("1e-3 N^2", st::Dimension::force_squared, "f"), 1e-3);
}

TEST(Units, RejectWithTheFieldNamed) {
  auto msg = [](const char* text, st::Dimension d) {
    try {
      (void)st::parse_quantity(text, d, "object.mass");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(msg("0.15", st::Dimension::mass), "object.mass: \"0.15\" has no unit; write e.g. \"1 kg\" (units: kg, g)");
  EXPECT_EQ(msg("0.15 N", st::Dimension::mass), "object.mass: unit \"N\" is a force; expected a mass in kg, g");
  EXPECT_EQ(msg("0.15 lb", st::Dimension::mass), "object.mass: unknown unit \"lb\"; expected a mass in kg, g");
  EXPECT_EQ(msg("heavy", st::Dimension::mass), "object.mass: \"heavy\" is not a mass; write a number and a unit, e.g. \"1 kg\"");
  EXPECT_EQ(msg("nan kg", st::Dimension::mass), "object.mass: \"nan kg\" is not finite; e.g. \"1 kg\"");
  EXPECT_EQ(msg("inf kg", st::Dimension::mass), "object.mass: \"inf kg\" is not finite; e.g. \"1 kg\"");
}

TEST(Study, DefaultIsTheThesisGripper) {
  const st::Study s = st::parse_study(st::default_study_text(), "<default>");
  const fb::BlmModel m = fb::thesis_dataset();
  EXPECT_LT((s.x_bar - m.x_bar).norm(), 1e-15);
  EXPECT_LT((s.u_nominal - m.u_bar).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(s.sigma(0), 1e-3);
  EXPECT_DOUBLE_EQ(s.force_bound, 15.35);
  EXPECT_DOUBLE_EQ(s.mass, 0.15);
  EXPECT_DOUBLE_EQ(s.safety_factor, 1.2);
  EXPECT_NEAR(s.z_score(), 1.6449, 1e-4);
  ASSERT_EQ(s.hinges.size(), 7u);
  EXPECT_DOUBLE_EQ(s.hinges[2].thickness, 0.79e-3);
  ASSERT_EQ(s.sensors.size(), 10u);
  const auto ref = fb::thesis_sensor_candidates();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(s.sensors[i].id, ref[i].id);
    EXPECT_EQ(s.sensors[i].kind, ref[i].kind);
    EXPECT_NEAR(s.sensors[i].sigma, ref[i].sigma, 1e-7 * ref[i].sigma);
  }
  EXPECT_DOUBLE_EQ(s.material.youngs_modulus, 1.42e9);
  EXPECT_EQ(s.best_sensors, (std::vector<int>{2, 8, 10}));
}

TEST(Study, JointConfidenceGivesBonferroni) {
  const auto s = st::parse_study(edited("mode =", "mode = \"joint\""), "s.toml");
  EXPECT_NEAR(s.z_score(), 2.5758, 1e-4);
}

TEST(Study, VarianceAndScalarSigmaAreAccepted) {
  auto text = edited("sigma =", "sigma = \"0.5 mm\"");
  const auto s = st::parse_study(text, "s.toml");
  EXPECT_DOUBLE_EQ(s.sigma(7), 0.5e-3);
}

struct BadStudy {
  const char* name;
  std::string key;   // line to replace (prefix)
  std::string line;  // replacement
  std::string message;
};

void PrintTo(const BadStudy& b, std::ostream* os) { *os << b.name; }

class StudyRejects : public ::testing::TestWithParam<BadStudy> {};

TEST_P(StudyRejects, WithOneLineNamingTheKey) {
  const auto& p = GetParam();
  const std::string msg = error_of(edited(p.key, p.line));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 0) << msg;
  EXPECT_NE(msg.find(p.message), std::string::npos) << "got: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, StudyRejects,
    ::testing::Values(
        BadStudy{"mass_without_unit", "mass =", "mass = 0.15",
                 "object.mass: 0.15 has no unit; write it as a string with its unit, e.g. \"1 kg\""},
        BadStudy{"mass_negative", "mass =", "mass = \"-0.15 kg\"", "object.mass: must be > 0 kg"},
        BadStudy{"mass_wrong_unit", "mass =", "mass = \"0.15 N\"", "object.mass: unit \"N\" is a force; expected a mass in kg, g"},
        BadStudy{"bound_zero", "force_bound =", "force_bound = \"0 N\"", "object.force_bound: must be > 0 N"},
        BadStudy{"bound_nan", "force_bound =", "force_bound = \"nan N\"", "object.force_bound: \"nan N\" is not finite"},
        BadStudy{"safety_below_one", "safety_factor =", "safety_factor = 0.9", "object.safety_factor: 0.9 is not valid; expected 1 to 100"},
        BadStudy{"safety_string", "safety_factor =", "safety_factor = \"1.2\"", "object.safety_factor: \"1.2\" is not a number"},
        BadStudy{"x_bar_short", "x_bar =", "x_bar = { unit = \"mm\", values = [0, -102] }",
                 "object.x_bar: 2 values given; the thesis gripper's object has five circles: x_o, y_o and x_i, y_i of each, 12 values"},
        BadStudy{"x_bar_bad_unit", "x_bar =", "x_bar = { unit = \"N\", values = [0,0,0,0,0,0,0,0,0,0,0,0] }",
                 "object.x_bar.unit: unit \"N\" is a force; expected a length"},
        BadStudy{"x_bar_plain_array", "x_bar =", "x_bar = [0, -102]",
                 "object.x_bar: [ 0, -102 ] is not valid; expected { unit = \"m\", values = [...] }"},
        BadStudy{"sigma_negative", "sigma =", "sigma = \"-1 mm\"", "object.sigma: every standard deviation must be >= 0 mm"},
        BadStudy{"unknown_key", "mass =", "mas = \"0.15 kg\"", "object.mas: unknown key; known keys here:"},
        BadStudy{"poisson_half", "poisson_ratio =", "poisson_ratio = 0.5",
                 "material.poisson_ratio: 0.5 is not valid; expected a value in (-1, 0.5)"},
        BadStudy{"modulus_zero", "youngs_modulus =", "youngs_modulus = \"0 GPa\"", "material.youngs_modulus: must be > 0 Pa"},
        BadStudy{"modulus_missing", "youngs_modulus =", "# no modulus",
                 "material.youngs_modulus: missing; expected a pressure, e.g. \"1 Pa\""},
        BadStudy{"hinge_thick", "thickness = \"0.790 mm\"", "thickness = \"6 mm\"",
                 "hinges[3].thickness: 6 mm is not valid; a leaf must be thinner than a quarter of its length (5.5 mm)"},
        BadStudy{"hinge_negative", "length = \"20 mm\"", "length = \"-20 mm\"",
                 "hinges[1].length: -20 mm is not valid; must be a finite length > 0 mm"},
        BadStudy{"hinge_id_twice", "id = 2", "id = 1", "hinges[1].id: 1 is used twice; hinge ids must be unique"},
        BadStudy{"sensor_kind", "kind = \"palm_force\"", "kind = \"thermometer\"",
                 "sensors[9].kind: \"thermometer\" is not valid; expected one of \"slider_position\", \"link_force\", \"hinge_angle\", "
                 "\"palm_force\""},
        BadStudy{"sensor_noise_zero", "noise = \"0.01 m\"", "noise = \"0 m\"",
                 "sensors[0].noise: must be > 0 (a noiseless sensor makes the update singular)"},
        BadStudy{"sensor_noise_unit", "noise = \"0.01 m\"", "noise = \"0.01 N\"",
                 "sensors[0].noise: unit \"N\" is a force; expected a length in m, mm, cm, um"},
        BadStudy{"sensor_unit", "unit = \"m\"", "unit = \"mm\"",
                 "sensors[0].unit: \"mm\" is not valid; a slider_position reads in m (write noise in any length unit)"},
        BadStudy{"sensor_id_twice", "id = 10", "id = 9", "sensors[9].id: 9 is used twice; sensor ids must be unique"},
        BadStudy{"level_one", "level =", "level = 1.0", "confidence.level: 1 is not valid; expected a value in [0.5, 1)"},
        BadStudy{"mode_unknown", "mode =", "mode = \"always\"",
                 "confidence.mode: \"always\" is not valid; expected one of \"per_constraint\", \"joint\""},
        BadStudy{"range_reversed", "actuator_range =", "actuator_range = { unit = \"N\", values = [50, 10] }",
                 "inputs.actuator_range: expected 0 N <= min < max"},
        BadStudy{"nominal_outside", "actuator_range =", "actuator_range = { unit = \"N\", values = [30, 60] }",
                 "inputs.nominal: the nominal actuator force must lie in actuator_range"},
        BadStudy{"subset_too_big", "max_subset_size =", "max_subset_size = 11",
                 "selection.max_subset_size: 11 is not valid; expected 1..10"},
        BadStudy{"best_unknown", "best_sensors =", "best_sensors = [2, 8, 12]",
                 "selection.best_sensors: 12 is not a sensor id of [[sensors]]"},
        BadStudy{"samples_negative", "samples =", "samples = -5", "monte_carlo.samples: -5 is not valid; expected 0..1000000"},
        BadStudy{"samples_float", "samples =", "samples = 1.5", "monte_carlo.samples: 1.5 is not an integer"},
        BadStudy{"malformed", "[study]", "[study", "s.toml:7: malformed TOML: Error while parsing table header: expected ']'"},
        BadStudy{"unknown_table", "[monte_carlo]", "[monte_carlo]\n[extra]\nx = 1\n[x]", "unknown key; known keys here:"}),
    [](const ::testing::TestParamInfo<BadStudy>& p) { return std::string(p.param.name); });

TEST(Study, MessagesCarryFileAndLine) {
  const std::string msg = error_of(edited("mass =", "mass = \"-1 kg\""));
  EXPECT_EQ(msg.rfind("s.toml:", 0), 0u) << msg;
  EXPECT_TRUE(std::regex_search(msg, std::regex("^s\\.toml:[0-9]+: object\\.mass"))) << msg;
}

TEST(Dataset, JsonRoundTripIsExact) {
  const fb::BlmModel m = fb::thesis_dataset();
  const fb::BlmModel back = st::dataset_from_json(nlohmann::json::parse(st::dataset_to_json(m).dump()), "d.json");
  EXPECT_EQ(back.name, "thesis");
  EXPECT_EQ((back.J_f - m.J_f).norm(), 0.0);
  EXPECT_EQ((back.H_f - m.H_f).norm(), 0.0);
  EXPECT_EQ((back.L_f - m.L_f).norm(), 0.0);
  EXPECT_EQ((back.J_z - m.J_z).norm(), 0.0);
  EXPECT_EQ((back.s_bar - m.s_bar).norm(), 0.0);
  EXPECT_EQ((back.x_bar - m.x_bar).norm(), 0.0);
}

TEST(Dataset, CarriesItsSizesAndNamesAndReadsADatasetWithoutThem) {
  // a two-contact, six-parameter, four-input model with names
  fb::BlmModel m;
  m.name = "two jaws";
  m.x_bar = Eigen::VectorXd::LinSpaced(6, -0.01, 0.01);
  m.u_bar = Eigen::Vector4d(0, 0, 20, 1);
  m.f_bar = Eigen::Vector2d(4.7, 4.7);
  m.J_f = Eigen::MatrixXd::Random(2, 6);
  m.H_f = Eigen::MatrixXd::Random(2, 6);
  m.L_f = Eigen::MatrixXd::Random(2, 4);
  m.s_bar = Eigen::Vector3d(1, 2, 3);
  m.J_z = Eigen::MatrixXd::Random(3, 6);
  m.contact_names = {"left jaw", "right jaw"};
  m.sensor_names = {"a", "b", "c"};
  const auto j = st::dataset_to_json(m);
  EXPECT_EQ(j["sizes"]["parameters"], 6);
  EXPECT_EQ(j["sizes"]["contacts"], 2);
  EXPECT_EQ(j["sizes"]["inputs"], 4);
  EXPECT_EQ(j["contacts"][1], "right jaw");
  EXPECT_EQ(j["inputs"][3], "f_a2");
  const auto back = st::dataset_from_json(nlohmann::json::parse(j.dump()), "d.json");
  EXPECT_EQ((back.J_f - m.J_f).norm(), 0.0);
  EXPECT_EQ((back.L_f - m.L_f).norm(), 0.0);
  EXPECT_EQ(back.contact_name(0), "left jaw");
  EXPECT_EQ(back.param_name(5), "y_2");
  // sizes are checked against every array
  auto bad = j;
  bad["sizes"]["contacts"] = 3;
  try {
    (void)st::dataset_from_json(bad, "d.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "d.json: f_bar: expected an array of 3 numbers");
  }
  // a dataset written before flexgrip carried sizes and names reads as before
  auto old = st::dataset_to_json(fb::thesis_dataset());
  for (const char* k : {"sizes", "actuator", "parameters", "contacts", "inputs", "sensors"}) old.erase(k);
  const auto thesis = st::dataset_from_json(old, "old.json");
  EXPECT_EQ(thesis.contact_count(), 5);
  EXPECT_EQ(thesis.param_count(), 12);
  EXPECT_EQ((thesis.J_z - fb::thesis_dataset().J_z).norm(), 0.0);
}

TEST(Dataset, RejectsWrongShapesNamingTheKey) {
  auto j = st::dataset_to_json(fb::thesis_dataset());
  j["J_f"].erase(0);
  try {
    (void)st::dataset_from_json(j, "d.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "d.json: J_f: 4 rows; expected 5");
  }
  j = st::dataset_to_json(fb::thesis_dataset());
  j["L_f"][1][2] = "x";
  try {
    (void)st::dataset_from_json(j, "d.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "d.json: L_f[1][2]: is not a number");
  }
}

TEST(YamlStudy, AnAliasBombIsRefusedBeforeItExpands) {
  // nine levels of ten aliases each: a billion values from 600 bytes
  std::string yaml = "study: {name: bomb}\nl0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i <= 9; ++i) {
    yaml += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) yaml += (k ? ", *l" : "*l") + std::to_string(i - 1);
    yaml += "]\n";
  }
  try {
    (void)st::parse_study_yaml(yaml, "bomb.yaml");
    FAIL() << "the alias bomb was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bomb.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("malformed YAML: "), std::string::npos) << m;
    EXPECT_NE(m.find("the document expands to more than 100000 values (aliases repeat whole subtrees); a study holds a few hundred"),
              std::string::npos)
        << m;
  }
}

TEST(MeasuredCurve, SkipsItsHeaderAndNamesTheRowThatIsNotTwoNumbers) {
  const auto c = flexgrip::study::parse_curve_csv("time,E\r\n# comment\n1, 10\n2,9\n", "t.csv", "relaxation modulus");
  EXPECT_EQ(c.times, (std::vector<double>{1, 2}));
  EXPECT_EQ(c.values, (std::vector<double>{10, 9}));
  try {
    (void)flexgrip::study::parse_curve_csv("1,10\n2,9abc\n", "t.csv", "relaxation modulus");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.csv:2: the row is not valid; expected two finite comma-separated numbers (time s, relaxation modulus)");
  }
}

TEST(StudyDocument, SetsValuesByKeyAndWritesThemInPlace) {
  const std::string text =
      "# a study fragment\n"
      "[gripper]\n"
      "contact_stiffness = \"3 N/mm\"   # the apple\n"
      "link_lengths = { unit = \"mm\", values = [68.3, 49.8, 42] }\n"
      "friction = 0.0\n"
      "[[mechanism.contacts]]\n"
      "name = \"pälm–side\"\n"
      "point = { unit = \"mm\", values = [1, 2] }  # ü after\n"
      "[[hinges]]\n"
      "id = 3\n"
      "thickness = \"0.79 mm\"\n";
  st::StudyDocument doc(text, "s.toml");
  const auto k = doc.value("gripper.contact_stiffness", "f");
  EXPECT_EQ(k.value, 3.0);
  EXPECT_EQ(k.unit, "N/mm");
  EXPECT_EQ(k.line, 3);
  EXPECT_EQ(doc.value("gripper.link_lengths[2]", "f").value, 49.8);
  EXPECT_EQ(doc.value("gripper.link_lengths[2]", "f").unit, "mm");
  EXPECT_EQ(doc.value("gripper.friction", "f").unit, "");
  EXPECT_EQ(doc.value("mechanism.contacts[pälm–side].point[2]", "f").value, 2.0);
  EXPECT_EQ(doc.value("hinges[3].thickness", "f").value, 0.79);
  doc.set("gripper.contact_stiffness", 4.25);
  doc.set("gripper.link_lengths[2]", 50.125);
  doc.set("gripper.friction", 0.15);
  doc.set("mechanism.contacts[pälm–side].point[2]", -3.5);
  doc.set("hinges[3].thickness", 0.8125);
  const std::string out = doc.text();
  EXPECT_EQ(out,
            "# a study fragment\n"
            "[gripper]\n"
            "contact_stiffness = \"4.25 N/mm\"   # the apple\n"
            "link_lengths = { unit = \"mm\", values = [68.3, 50.125, 42] }\n"
            "friction = 0.15\n"
            "[[mechanism.contacts]]\n"
            "name = \"pälm–side\"\n"
            "point = { unit = \"mm\", values = [1, -3.5] }  # ü after\n"
            "[[hinges]]\n"
            "id = 3\n"
            "thickness = \"0.8125 mm\"\n");
  // what was set reads back from the written text
  st::StudyDocument back(out, "s.toml");
  EXPECT_EQ(back.value("mechanism.contacts[pälm–side].point[2]", "f").value, -3.5);
  EXPECT_EQ(back.value("gripper.contact_stiffness", "f").value, 4.25);
}
