#pragma once
/// @file Reading an input file whole, and a strict number: what every reader of flexgrip's
/// formats (studies, datasets, measured curves) starts from, and the measured curves' CSV.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flexgrip::study {

/// The largest input file flexgrip reads (a study, a dataset, a measured curve): 64 MiB.
inline constexpr std::size_t largest_input_file = std::size_t{64} << 20;

/// The whole of the file at `path` ("-": standard input, read once and kept). Throws IoError
/// naming the path and `what` it should hold when it does not exist, is a folder, is neither a
/// regular file nor a pipe (a device), is larger than largest_input_file or cannot be read.
[[nodiscard]] std::string read_input_file(const std::string& path, const std::string& what);

/// `field` as a finite number, the whole of it (spaces around allowed; a leading + too); empty
/// otherwise. One cell of the CSV files flexgrip reads.
[[nodiscard]] std::optional<double> strict_number(std::string_view field);

/// A measured curve (the creep fit's relaxation or creep data): two comma-separated numbers per
/// row (time s, value); '#' comments and header rows before the first number skipped. `source` names the file in
/// messages, `what` the value column. Throws std::invalid_argument naming the row.
struct Curve {
  std::vector<double> times, values;
};
[[nodiscard]] Curve parse_curve_csv(std::string_view text, const std::string& source, const std::string& what);

}  // namespace flexgrip::study
