#pragma once
/// @file YAML studies: the study library's (study/yaml_study.hpp), named in app's namespace.

#include "study/yaml_study.hpp"

namespace flexgrip::app {

using study::is_yaml_path;
using study::toml_from_yaml;
using study::TranslatedStudy;
using study::yaml_from_toml;

}  // namespace flexgrip::app
