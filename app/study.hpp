#pragma once
/// @file Reading a study: the study library's reader (study/study_file.hpp), named in app's
/// namespace for the commands.

#include "study/study_file.hpp"

namespace flexgrip::app {

using study::Study;
using Material = study::Material;
using GripperSpec = study::Gripper;
using MechanismSpec = reduction::MechanismDescription;

using study::default_study_text;
using study::LineLabels;
using study::load_study;
using study::parse_study;
using study::parse_study_yaml;
using study::study_source;

}  // namespace flexgrip::app
