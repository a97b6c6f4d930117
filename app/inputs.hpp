#pragma once
/// @file Inputs that are not studies: files read whole, the command line's lists (sensor ids,
/// readings, --x/--u values) and the creep-fit CSV curves. Small and free of the solvers, so that
/// the fuzz targets (tests/fuzz) build them alone.

#include "app/study.hpp"
#include "app/units.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flexgrip::app {

/// The largest input file flexgrip reads (a study, a dataset, a measured curve): 64 MiB.
inline constexpr std::size_t largest_input_file = std::size_t{64} << 20;

/// The whole of the file at `path` ("-": standard input, read once and kept). Throws IoError
/// naming the path and `what` it should hold when it does not exist, is a folder, is neither a
/// regular file nor a pipe (a device), is larger than largest_input_file or cannot be read.
[[nodiscard]] std::string read_input_file(const std::string& path, const std::string& what);

/// Parses "2,8,10" into ids; "" or "none" is the empty set. Throws std::invalid_argument.
[[nodiscard]] std::vector<int> parse_id_list(const std::string& text, const std::string& option);

/// The same, where each item is a sensor's id or its name among `candidates`
/// ("2,left coupler,10"). Throws std::invalid_argument listing the sensors for an unknown name.
[[nodiscard]] std::vector<int> parse_sensor_list(const std::string& text, const std::string& option,
                                                 const std::vector<blm::SensorCandidate>& candidates);

/// Parses "2=-10.1,8=-11.3N,10=-0.6 N" into (id, SI value) pairs; units follow each sensor's
/// kind. Throws std::invalid_argument.
[[nodiscard]] std::vector<std::pair<int, double>> parse_readings(const std::string& text, const Study& study);

/// Parses "a,b,c unit" lists (a bare number takes the unit written after the last value) of
/// exactly `count` values (0: any number of them), SI. Throws std::invalid_argument naming the option.
[[nodiscard]] std::vector<double> parse_value_list(const std::string& text, Dimension d, std::size_t count, const std::string& option);

/// `field` as a finite number, the whole of it (spaces around allowed; a leading + too); empty
/// otherwise. One cell of the CSV files flexgrip reads.
[[nodiscard]] std::optional<double> strict_number(std::string_view field);

/// A measured curve for `flexgrip creep fit`: two comma-separated numbers per row (time s, value);
/// '#' comments and header rows before the first number skipped. `source` names the file in
/// messages, `what` the value column. Throws std::invalid_argument naming the row.
struct Curve {
  std::vector<double> times, values;
};
[[nodiscard]] Curve parse_curve_csv(std::string_view text, const std::string& source, const std::string& what);

}  // namespace flexgrip::app
