#pragma once
/// @file Reading and writing BLM datasets as JSON (docs/input-format.md, "Datasets").

#include "blm/blm_model.hpp"
#include "study/study.hpp"

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace flexgrip::study {

/// A dataset as JSON: name, x_bar [m], u_bar [N], f_bar [N], J_f (5×12, N/m), H_f (5×12, 1/m),
/// L_f (5×3), s_bar (n, SI), J_s (n×12, SI/m); matrices as arrays of rows.
[[nodiscard]] nlohmann::json dataset_to_json(const blm::BlmModel& model);

/// Inverse of dataset_to_json; throws std::invalid_argument naming the key for a missing key or
/// a wrong shape.
[[nodiscard]] blm::BlmModel dataset_from_json(const nlohmann::json& j, const std::string& source);

/// A dataset from JSON text; `source` names it in messages. Throws std::invalid_argument (one
/// line) for malformed JSON, a missing or unknown key, a wrong shape or a number that is not finite.
[[nodiscard]] blm::BlmModel parse_dataset(std::string_view text, const std::string& source);

/// "thesis" or a path to a JSON dataset file.
[[nodiscard]] blm::BlmModel load_dataset(const std::string& name_or_path);

/// The BLM a study's estimator, sensor selection and control law run on: `option` ("thesis",
/// "regenerated", a file, "auto", or empty for the study's own choice) against the study's
/// `dataset` policy (the thesis's matrices for the thesis's design, regenerated otherwise).
/// `warning` is set when the thesis's matrices are used for another design.
[[nodiscard]] blm::BlmModel resolve_dataset(const Study& study, const std::string& option, std::string& warning);

}  // namespace flexgrip::study
