#pragma once
/// @file Quantities with units: the study library's (study/units.hpp), named in app's namespace.

#include "study/units.hpp"

namespace flexgrip::app {

using study::accepted_units;
using study::Dimension;
using study::dimension_name;
using study::find_unit;
using study::parse_quantity;
using study::si_unit;
using study::unit_factor;
using study::UnitInfo;

}  // namespace flexgrip::app
