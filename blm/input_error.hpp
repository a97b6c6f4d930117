#pragma once
/// @file blm's name for the project's bad-input error (errors/errors.hpp).

#include "errors/errors.hpp"

namespace flexgrip::blm {

using flexgrip::InputError;
using flexgrip::number;

}  // namespace flexgrip::blm
