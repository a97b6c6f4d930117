#pragma once
/// @file A gripper study: everything the `flexgrip` commands read from a study file.

#include "blm/blm_model.hpp"
#include "blm/confidence.hpp"
#include "blm/control_law.hpp"
#include "blm/sensor_selection.hpp"
#include "fem/material/prony.hpp"
#include "mesh/hinge_geometry.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexgrip::app {

/// Linear-elastic description of the printed polymer (SI).
struct MaterialSpec {
  std::string name = "PA2200";
  double youngs_modulus = 1.42e9;  ///< Pa
  double poisson_ratio = 0.4;      ///< dimensionless, (−1, 0.5)
  double density = 930.0;          ///< kg/m³
};

/// The PRBM of the gripper (docs/gripper-model.md): where its numbers come from.
struct GripperSpec {
  std::string hinge_model = "fem";   ///< "fem" (2-D FEM of each hinge) or "table" (thesis Table VI)
  double contact_radius = 0.038;     ///< m, every circle of the object
  double contact_stiffness = 3.0e3;  ///< N/m
  double object_support = 200.0;     ///< N/m
  bool load_dependence = true;       ///< hinge stiffness follows the axial load (dK/dN)
  double friction = 0.0;             ///< Coulomb coefficient at the contacts (0: frictionless, as the thesis)
};

/// A planar mechanism written out in the study ([mechanism], docs/input-format.md): bodies,
/// flexure hinges (placed by Table VI id), guides, contacts and sensors, referring to each other
/// by name. When present it replaces flexgrip's reconstruction of the thesis gripper. SI.
struct MechanismSpec {
  struct Body {
    std::string name;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  };
  struct Hinge {
    std::string name, body_a, body_b;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();
    double bisector = 0.0;  ///< rad
    int hinge_id = 1;       ///< Table VI hinge whose model it carries
    bool mirrored = false;  ///< the mirror image of that hinge (the other finger)
    double neutral = 0.0;   ///< rad
    Eigen::Vector2d neutral_offset = Eigen::Vector2d::Zero();
  };
  struct Guide {
    std::string name, body_a, body_b;
    Eigen::Vector2d point = Eigen::Vector2d::Zero(), direction = Eigen::Vector2d::UnitY();
    double stiffness_along = 0.0, stiffness_across = 1e7, stiffness_rotation = 1e4, rest = 0.0;
  };
  struct Contact {
    std::string name, body;
    Eigen::Vector2d point = Eigen::Vector2d::Zero(), normal = Eigen::Vector2d::UnitX();
    int circle = 1;  ///< 1..5
    double radius = 0.038, stiffness = 3e3;
  };
  struct Sensor {
    std::string name, kind, of;  ///< kind: slider_position | link_force | hinge_angle | contact_force; of: a body, hinge or contact name
    std::string link;            ///< link_force: the link's body
    Eigen::Vector2d direction = Eigen::Vector2d::UnitY(), other_end = Eigen::Vector2d::Zero();
    double offset = 0.0;
  };
  std::vector<Body> bodies;  ///< without the ground, which is always body "ground"
  std::vector<Hinge> hinges;
  std::vector<Guide> guides;
  std::vector<Contact> contacts;
  std::vector<Sensor> sensors;
  std::string slider, object;
  Eigen::Vector2d actuation = -Eigen::Vector2d::UnitY();
  double object_rotation_support = 1e3;  ///< N·m/rad
};

/// A study as read from a TOML file (docs/input-format.md). All values SI.
struct Study {
  std::string source;   ///< file it came from, or "<default>"
  std::string name;
  std::string dataset;  ///< "thesis" or a path to a dataset JSON file
  MaterialSpec material;
  std::vector<mesh::HingeGeometry> hinges;
  std::vector<double> link_lengths;  ///< m
  GripperSpec gripper;
  std::optional<MechanismSpec> mechanism;
  fem::PronySeries prony = fem::assumed_pa2200_series();  ///< [creep]: the material's relaxation function
  std::string prony_source = "assumed";                   ///< "assumed" or where the series came from
  blm::ParamVector x_bar;            ///< m
  blm::ParamVector sigma;            ///< m
  double force_bound = 15.35;        ///< N
  double mass = 0.15;                ///< kg
  double safety_factor = 1.2;
  blm::InputVector u_nominal;        ///< N
  double actuator_min = 0.0;         ///< N
  double actuator_max = 100.0;       ///< N
  std::vector<blm::SensorCandidate> sensors;
  blm::ConfidenceMode confidence_mode = blm::ConfidenceMode::per_constraint;
  double confidence_level = 0.95;
  std::optional<double> z_score_override;
  int max_subset_size = 3;
  blm::Direction rank_direction = blm::Direction::y;
  int greedy_size = 5;
  std::vector<int> best_sensors;  ///< empty = best ranked
  int monte_carlo_samples = 10000;
  std::uint64_t seed = 1;

  /// z-score of the chance constraints (override, or from mode and level over 10 constraints).
  [[nodiscard]] double z_score() const;
  /// Control options with this study's bound, range and z-score.
  [[nodiscard]] blm::ControlOptions control_options() const;
  /// Selection options with this study's Monte-Carlo and ranking settings.
  [[nodiscard]] blm::SelectionOptions selection_options() const;
  /// Prior N(x̄, diag σ²).
  [[nodiscard]] blm::Gaussian prior() const;
};

/// The embedded default study (the thesis gripper), as TOML text.
[[nodiscard]] std::string_view default_study_text();

/// Parses a study. Throws std::invalid_argument with one line "SOURCE:LINE: key: problem" for
/// malformed TOML, unknown keys, wrong types, missing or impossible values.
[[nodiscard]] Study parse_study(std::string_view text, const std::string& source);

/// Parses a study written in YAML (app/yaml_study.hpp): its TOML translation, with errors at
/// the YAML line.
[[nodiscard]] Study parse_study_yaml(std::string_view text, const std::string& source);

/// Reads and parses a study file (YAML by a .yaml/.yml name); an empty path gives the default.
[[nodiscard]] Study load_study(const std::string& path);

}  // namespace flexgrip::app
