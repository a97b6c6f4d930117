#pragma once
/// @file Reading and writing BLM datasets as JSON (docs/input-format.md, "Datasets").

#include "blm/blm_model.hpp"

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace flexgrip::app {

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

}  // namespace flexgrip::app
