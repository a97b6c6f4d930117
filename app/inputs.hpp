#pragma once
/// @file Inputs that are not studies: files read whole, the command line's lists (sensor ids,
/// readings, --x/--u values) and the creep-fit CSV curves. Small and free of the solvers, so that
/// the fuzz targets (tests/fuzz) build them alone.

#include "study/input_file.hpp"
#include "study/study_file.hpp"
#include "study/units.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flexgrip::app {

/// Parses "2,8,10" into ids; "" or "none" is the empty set. Throws std::invalid_argument.
[[nodiscard]] std::vector<int> parse_id_list(const std::string& text, const std::string& option);

/// The same, where each item is a sensor's id or its name among `candidates`
/// ("2,left coupler,10"). Throws std::invalid_argument listing the sensors for an unknown name.
[[nodiscard]] std::vector<int> parse_sensor_list(const std::string& text, const std::string& option,
                                                 const std::vector<blm::SensorCandidate>& candidates);

/// Parses "2=-10.1,8=-11.3N,10=-0.6 N" into (id, SI value) pairs; units follow each sensor's
/// kind. Throws std::invalid_argument.
[[nodiscard]] std::vector<std::pair<int, double>> parse_readings(const std::string& text, const study::Study& study);

/// Parses "a,b,c unit" lists (a bare number takes the unit written after the last value) of
/// exactly `count` values (0: any number of them), SI. Throws std::invalid_argument naming the option.
[[nodiscard]] std::vector<double> parse_value_list(const std::string& text, study::Dimension d, std::size_t count,
                                                   const std::string& option);

}  // namespace flexgrip::app
