#include "app/inputs.hpp"

#include "app/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <vector>

namespace flexgrip::app {

namespace {

/// `parse()`, with the message of a std::invalid_argument it throws put on one line: messages
/// quote the option's text, which may hold newlines.
template <class Parse>
auto on_one_line(Parse&& parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    throw InputError(one_line(e.what()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(one_line(e.what()));
  }
}

std::vector<int> id_list(const std::string& text, const std::string& option) {
  std::vector<int> ids;
  if (text.empty() || text == "none") return ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int id = 0;
    const char* first = item.data();
    const char* last = item.data() + item.size();
    while (first != last && std::isspace(static_cast<unsigned char>(*first))) ++first;  // "2, 8, 10"
    while (last != first && std::isspace(static_cast<unsigned char>(last[-1]))) --last;
    const auto [ptr, ec] = std::from_chars(first, last, id);
    if (ec != std::errc() || ptr == first || ptr != last)
      throw std::invalid_argument(option + ": \"" + item + "\" is not a sensor id; expected a list like 2,8,10");
    ids.push_back(id);
  }
  return ids;
}

std::vector<std::pair<int, double>> readings(const std::string& text, const study::Study& study) {
  std::vector<std::pair<int, double>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("--readings: \"" + item + "\" is not valid; expected ID=VALUE[UNIT], e.g. 10=-0.6N");
    const auto ids = id_list(item.substr(0, eq), "--readings");
    if (ids.size() != 1) throw std::invalid_argument("--readings: \"" + item + "\" is not valid; expected ID=VALUE[UNIT]");
    const int id = ids[0];
    const auto it = std::find_if(study.sensors.begin(), study.sensors.end(), [id](const auto& c) { return c.id == id; });
    if (it == study.sensors.end())
      throw std::invalid_argument("--readings: sensor " + std::to_string(id) + " is not a sensor of the study");
    if (std::any_of(out.begin(), out.end(), [id](const auto& p) { return p.first == id; }))
      throw std::invalid_argument("--readings: sensor " + std::to_string(id) + " is given twice");
    const study::Dimension d = it->unit == "m"     ? study::Dimension::length
                               : it->unit == "rad" ? study::Dimension::angle
                                                   : study::Dimension::force;
    std::string value = item.substr(eq + 1);
    const bool has_unit = !value.empty() && std::isalpha(static_cast<unsigned char>(value.back()));
    if (!has_unit) value += " " + it->unit;
    const double v = study::parse_quantity(value, d, "--readings: sensor " + std::to_string(id));
    // a reading of 10 km, 10 kN or 10⁴ rad is no gripper's
    if (!(std::abs(v) <= 1e4))
      throw InputError("--readings: sensor " + std::to_string(id), fmt::format("{:g} (SI)", v), "expected |reading| <= 1e4 (m, N or rad)");
    out.emplace_back(id, v);
  }
  if (out.empty()) throw std::invalid_argument("--readings: empty; expected ID=VALUE[UNIT],...");
  return out;
}

std::vector<double> value_list(const std::string& text, study::Dimension d, std::size_t count, const std::string& option) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) items.push_back(item);
  if (count != 0 && items.size() != count)
    throw std::invalid_argument(fmt::format("{}: {} values given; expected {} (for example \"{}\")", option, items.size(), count,
                                            count == 3 ? "0,0,20 N" : "0,-102,-4.8,1.5,-2.9,-4,4.8,1.5,2.9,-4,0,5 mm"));
  // a bare number takes the unit written after the last value
  std::string unit;
  {
    const std::string& last = items.back();
    const auto pos = last.find_first_not_of("0123456789+-.eE ");
    if (pos != std::string::npos) unit = last.substr(pos);
  }
  std::vector<double> out;
  for (auto& it : items) {
    const bool bare = it.find_first_not_of("0123456789+-.eE ") == std::string::npos;
    if (bare && unit.empty())
      throw std::invalid_argument(option + ": \"" + it + "\" has no unit; write one after the last value (" + study::accepted_units(d) +
                                  ")");
    out.push_back(study::parse_quantity(bare ? it + " " + unit : it, d, option));
  }
  return out;
}

}  // namespace

std::vector<int> parse_id_list(const std::string& text, const std::string& option) {
  return on_one_line([&] { return id_list(text, option); });
}

std::vector<int> parse_sensor_list(const std::string& text, const std::string& option,
                                   const std::vector<blm::SensorCandidate>& candidates) {
  return on_one_line([&] {
    std::vector<int> ids;
    if (text.empty() || text == "none") return ids;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto first = item.find_first_not_of(" \t");
      const std::string name = first == std::string::npos ? std::string() : item.substr(first, item.find_last_not_of(" \t") - first + 1);
      const bool number = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
      if (number) {
        ids.push_back(id_list(name, option).front());
        continue;
      }
      const auto it = std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) { return !c.name.empty() && c.name == name; });
      if (it == candidates.end()) {
        std::string known;
        for (const auto& c : candidates) known += (known.empty() ? "" : ", ") + std::to_string(c.id) + (c.name.empty() ? "" : " " + c.name);
        throw std::invalid_argument(option + ": \"" + item + "\" is not a sensor id or name; the sensors are " + known);
      }
      ids.push_back(it->id);
    }
    return ids;
  });
}

std::vector<std::pair<int, double>> parse_readings(const std::string& text, const study::Study& study) {
  return on_one_line([&] { return readings(text, study); });
}

std::vector<double> parse_value_list(const std::string& text, study::Dimension d, std::size_t count, const std::string& option) {
  return on_one_line([&] { return value_list(text, d, count, option); });
}

}  // namespace flexgrip::app
