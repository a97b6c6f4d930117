#pragma once
/// @file Reading an input file whole, and a strict number: what every reader of flexgrip's
/// formats (studies, datasets, measured curves) starts from.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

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

}  // namespace flexgrip::study
