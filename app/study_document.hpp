#pragma once
/// @file A study's text as a document of keyed values: the study library's
/// (study/study_document.hpp), named in app's namespace.

#include "app/study.hpp"
#include "app/units.hpp"
#include "study/study_document.hpp"

namespace flexgrip::app {

using study::canonical_key;
using study::DocumentValue;
using study::study_toml_text;
using study::StudyDocument;
using study::with_overrides;

}  // namespace flexgrip::app
