#pragma once
/// @file BLM datasets as JSON: the study library's (study/dataset_file.hpp), named in app's namespace.

#include "study/dataset_file.hpp"

namespace flexgrip::app {

using study::dataset_from_json;
using study::dataset_to_json;
using study::load_dataset;
using study::parse_dataset;
using study::resolve_dataset;

}  // namespace flexgrip::app
