#pragma once
/// @file A command's own table of the study file: the study library's reader
/// (study/toml_section.hpp), named in app's namespace.

#include "study/toml_section.hpp"

namespace flexgrip::app {

using study::entries;
using study::parse_command_toml;
using study::Section;

}  // namespace flexgrip::app
