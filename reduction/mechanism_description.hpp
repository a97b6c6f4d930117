#pragma once
/// @file A planar mechanism described by names (the study's [mechanism] table,
/// docs/input-format.md) and its resolution into a `Mechanism` of indices.
///
/// Bodies, hinges, guides, contacts and sensors refer to each other by name; `build_mechanism`
/// checks every reference and lists the known names when one is unknown. Hinges carry a hinge
/// model chosen by its id (thesis Table VI numbering for the thesis gripper). SI throughout.

#include "reduction/planar_mechanism.hpp"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::reduction {

struct MechanismDescription {
  struct Body {
    std::string name;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< m, world
  };
  struct Hinge {
    std::string name, body_a, body_b;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();           ///< m, world
    double bisector = 0.0;                                     ///< rad
    int hinge_id = 1;                                          ///< id of the hinge model it carries
    bool mirrored = false;                                     ///< the mirror image of that model (the other finger)
    double neutral = 0.0;                                      ///< rad
    Eigen::Vector2d neutral_offset = Eigen::Vector2d::Zero();  ///< m
  };
  struct Guide {
    std::string name, body_a, body_b;
    Eigen::Vector2d point = Eigen::Vector2d::Zero(), direction = Eigen::Vector2d::UnitY();
    double stiffness_along = 0.0, stiffness_across = 1e7, stiffness_rotation = 1e4, rest = 0.0;  ///< N/m, N/m, N·m/rad, m
  };
  struct Contact {
    std::string name, body;
    Eigen::Vector2d point = Eigen::Vector2d::Zero(), normal = Eigen::Vector2d::UnitX();
    int circle = 1;                          ///< 1..circles, thesis eq. 1
    double radius = 0.038, stiffness = 3e3;  ///< m, N/m
    /// N: the largest force it may carry (empty: the object's force bound) and the least it must
    /// keep (empty: 0)
    std::optional<double> crush_force, min_force;
    /// false: the value is the gripper-wide default of the study it was read from (a study file's
    /// contact that states no radius or stiffness of its own follows [gripper]'s)
    bool radius_given = true, stiffness_given = true;
  };
  struct Sensor {
    std::string name;
    std::string kind;  ///< slider_position | link_force | hinge_angle | contact_force | strain_gauge
    std::string of;    ///< a body (slider_position), hinge (link_force, hinge_angle) or contact name
    std::string link;  ///< link_force: the link's body
    Eigen::Vector2d direction = Eigen::Vector2d::UnitY(), other_end = Eigen::Vector2d::Zero();
    double offset = 0.0;
    fem::StrainGauge gauge;  ///< strain_gauge: on the hinge as placed (a mirrored hinge's own frame)
  };
  std::vector<Body> bodies;  ///< without the ground, which is always body "ground"
  std::vector<Hinge> hinges;
  std::vector<Guide> guides;
  std::vector<Contact> contacts;
  std::vector<Sensor> sensors;
  struct Actuator {
    std::string name, body;
    Eigen::Vector2d direction = -Eigen::Vector2d::UnitY();  ///< unit, world
  };
  std::vector<Actuator> more_actuators;  ///< inputs u_4, u_5, ...
  std::string slider, object;            ///< body names
  Eigen::Vector2d actuation = -Eigen::Vector2d::UnitY();
  int circles = 5;                       ///< circles of the object
  bool reference_point = true;           ///< x starts with the object's reference point (Mechanism::reference_point)
  double object_rotation_support = 1e3;  ///< N·m/rad
};

/// The mechanism with every name resolved. `models` holds the hinge models a hinge may name by
/// its `hinge_id` (HingeModel::id). Throws InputError naming the field
/// ("mechanism.hinges[2].body_a: \"palm\" is not valid; the bodies are ground, …") for an unknown
/// or repeated name, an unknown hinge id or sensor kind, and whatever Mechanism::validate rejects.
[[nodiscard]] Mechanism build_mechanism(const MechanismDescription& description, const std::vector<HingeModel>& models,
                                        double object_support);

/// The description of a mechanism (the inverse of build_mechanism for its names): what
/// `flexgrip prbm --print-mechanism` writes. A hinge is `mirrored` when either body's name
/// starts with "right" (the thesis gripper's convention).
[[nodiscard]] MechanismDescription describe_mechanism(const Mechanism& m);

}  // namespace flexgrip::reduction
