#include "study/dataset_file.hpp"

#include "blm/thesis_dataset.hpp"
#include "errors/errors.hpp"
#include "study/input_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexgrip::study {

namespace {

nlohmann::json rows(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

/// The largest magnitude a dataset entry may have (SI units): beyond it the estimator's products
/// overflow, and no gripper's force, stiffness or reading comes near it.
constexpr double largest_entry = 1e15;

double bounded(double v, const std::string& where) {
  if (!(std::abs(v) <= largest_entry))
    throw std::invalid_argument(
        fmt::format("{}: {:g} is out of range; expected a magnitude up to {:g} (SI units)", where, v, largest_entry));
  return v;
}

Eigen::MatrixXd read_matrix(const nlohmann::json& j, const std::string& key, const std::string& source, Eigen::Index rows_expected,
                            Eigen::Index cols_expected) {
  const std::string where = source + ": " + key;
  if (!j.contains(key)) throw std::invalid_argument(where + ": missing");
  const auto& a = j.at(key);
  if (!a.is_array()) throw std::invalid_argument(where + ": is not an array of rows");
  const auto nr = static_cast<Eigen::Index>(a.size());
  if (rows_expected >= 0 && nr != rows_expected)
    throw std::invalid_argument(where + ": " + std::to_string(nr) + " rows; expected " + std::to_string(rows_expected));
  Eigen::MatrixXd m(nr, cols_expected);
  for (Eigen::Index r = 0; r < nr; ++r) {
    const auto& row = a[static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols_expected)
      throw std::invalid_argument(where + "[" + std::to_string(r) + "]: expected a row of " + std::to_string(cols_expected) + " numbers");
    for (Eigen::Index c = 0; c < cols_expected; ++c) {
      const auto& v = row[static_cast<std::size_t>(c)];
      if (!v.is_number()) throw std::invalid_argument(where + "[" + std::to_string(r) + "][" + std::to_string(c) + "]: is not a number");
      m(r, c) = bounded(v.get<double>(), where + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  }
  return m;
}

Eigen::VectorXd read_vector(const nlohmann::json& j, const std::string& key, const std::string& source, Eigen::Index size) {
  const std::string where = source + ": " + key;
  if (!j.contains(key)) throw std::invalid_argument(where + ": missing");
  const auto& a = j.at(key);
  if (!a.is_array() || (size >= 0 && static_cast<Eigen::Index>(a.size()) != size))
    throw std::invalid_argument(where + ": expected an array of " + (size >= 0 ? std::to_string(size) : std::string("n")) + " numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number()) throw std::invalid_argument(where + "[" + std::to_string(i) + "]: is not a number");
    v(static_cast<Eigen::Index>(i)) = bounded(a[i].get<double>(), where + "[" + std::to_string(i) + "]");
  }
  return v;
}

std::vector<std::string> read_names(const nlohmann::json& j, const std::string& key, const std::string& source) {
  if (!j.contains(key)) return {};
  const auto& a = j.at(key);
  if (!a.is_array()) throw std::invalid_argument(source + ": " + key + ": expected an array of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) throw std::invalid_argument(source + ": " + key + "[" + std::to_string(i) + "]: is not a string");
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

std::vector<std::string> all_names(int n, const std::function<std::string(int)>& name) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(name(i));
  return out;
}

}  // namespace

nlohmann::json dataset_to_json(const blm::BlmModel& m) {
  nlohmann::json j;
  j["name"] = m.name;
  j["units"] = {{"x_bar", "m"}, {"u_bar", "N"}, {"f_bar", "N"}, {"J_f", "N/m"}, {"H_f", "1/m"}, {"L_f", "N/N"}, {"s_bar", "SI (m, N, rad)"},
                {"J_s", "SI/m"}};
  j["x_bar"] = vec(m.x_bar);
  j["u_bar"] = vec(m.u_bar);
  j["f_bar"] = vec(m.f_bar);
  j["J_f"] = rows(m.J_f);
  j["H_f"] = rows(m.H_f);
  j["L_f"] = rows(m.L_f);
  j["s_bar"] = vec(m.s_bar);
  j["J_s"] = rows(m.J_z);
  j["sizes"] = {
      {"parameters", m.param_count()}, {"contacts", m.contact_count()}, {"inputs", m.input_count()}, {"sensors", m.sensor_count()}};
  j["actuator"] = m.actuator;
  j["parameters"] = all_names(m.param_count(), [&](int i) { return m.param_name(i); });
  j["contacts"] = all_names(m.contact_count(), [&](int i) { return m.contact_name(i); });
  j["inputs"] = all_names(m.input_count(), [&](int i) { return m.input_name(i); });
  j["sensors"] = all_names(m.sensor_count(), [&](int i) { return m.sensor_name(i); });
  return j;
}

blm::BlmModel dataset_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a dataset must be a JSON object");
  blm::BlmModel m;
  m.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : source;
  static const char* known[] = {"name",  "units", "x_bar", "u_bar",    "f_bar",      "J_f",      "H_f",    "L_f",
                                "s_bar", "J_s",   "sizes", "actuator", "parameters", "contacts", "inputs", "sensors"};
  std::size_t position = 0;
  for (const auto& [key, value] : j.items()) {  // (the key itself is not quoted: the file may be anyone's)
    ++position;
    if (std::find(std::begin(known), std::end(known), key) == std::end(known)) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw std::invalid_argument(
          fmt::format("{}: key {} of the object (in sorted order) is not a dataset key; known keys: {}", source, position, list));
    }
  }
  // sizes: from "sizes" when given (checked against every array), else from x_bar, f_bar, u_bar
  // and s_bar (a dataset written before flexgrip carried its sizes)
  const auto size_of = [&](const char* what, const char* vector_key) -> Eigen::Index {
    if (j.contains("sizes")) {
      const auto& s = j.at("sizes");
      if (!s.is_object() || !s.contains(what) || !s.at(what).is_number_integer() || s.at(what).get<long long>() < 1 ||
          s.at(what).get<long long>() > 100000)
        throw std::invalid_argument(source + ": sizes." + what + ": expected an integer 1..100000");
      return static_cast<Eigen::Index>(s.at(what).get<long long>());
    }
    if (!j.contains(vector_key) || !j.at(vector_key).is_array()) return -1;  // read_vector says what is missing
    return static_cast<Eigen::Index>(j.at(vector_key).size());
  };
  const Eigen::Index nx = size_of("parameters", "x_bar"), nc = size_of("contacts", "f_bar"), nu = size_of("inputs", "u_bar"),
                     ns = size_of("sensors", "s_bar");
  m.x_bar = read_vector(j, "x_bar", source, nx);
  m.u_bar = read_vector(j, "u_bar", source, nu);
  m.f_bar = read_vector(j, "f_bar", source, nc);
  m.J_f = read_matrix(j, "J_f", source, nc, m.x_bar.size());
  m.H_f = read_matrix(j, "H_f", source, nc, m.x_bar.size());
  m.L_f = read_matrix(j, "L_f", source, nc, m.u_bar.size());
  m.s_bar = read_vector(j, "s_bar", source, ns);
  m.J_z = read_matrix(j, "J_s", source, m.s_bar.size(), m.x_bar.size());
  if (j.contains("actuator")) {
    const auto& a = j.at("actuator");
    if (!a.is_number_integer() || a.get<long long>() < 2 || a.get<long long>() >= m.u_bar.size())
      throw std::invalid_argument(source + ": actuator: expected the index in u_bar of the controlled actuator force, 2.." +
                                  std::to_string(m.u_bar.size() - 1));
    m.actuator = static_cast<int>(a.get<long long>());
  }
  m.param_names = read_names(j, "parameters", source);
  m.contact_names = read_names(j, "contacts", source);
  m.input_names = read_names(j, "inputs", source);
  m.sensor_names = read_names(j, "sensors", source);
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return m;
}

blm::BlmModel parse_dataset(std::string_view text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {  // where, never what: the file's bytes are not quoted
    throw std::invalid_argument(
        fmt::format("{}: malformed JSON at byte {}; a dataset is a JSON object as `flexgrip dataset --json` writes", source, e.byte));
  } catch (const nlohmann::json::exception&) {  // a number beyond a double (1e400)
    throw std::invalid_argument(source + ": a number in it is beyond the range of a double; a dataset entry's magnitude is at most 1e15");
  }
  try {
    return dataset_from_json(j, source);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(one_line(e.what()));  // keys quoted from the input may hold newlines
  }
}

blm::BlmModel load_dataset(const std::string& name_or_path) {
  if (name_or_path == "thesis") return blm::thesis_dataset();
  return parse_dataset(read_input_file(name_or_path, "a BLM dataset (JSON; or use \"thesis\")"), name_or_path);
}

}  // namespace flexgrip::study
