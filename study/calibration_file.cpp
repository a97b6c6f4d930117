#include "study/calibration_file.hpp"

#include "errors/errors.hpp"
#include "study/dataset_file.hpp"
#include "study/input_file.hpp"
#include "study/models.hpp"
#include "study/study_keys.hpp"
#include "study/toml_section.hpp"
#include "study/units.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace flexgrip::study {

namespace {

std::filesystem::path beside(const std::string& study_path, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || study_path.empty()) return p;
  return std::filesystem::path(study_path).parent_path() / p;
}

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t\r"));
  s.erase(s.find_last_not_of(" \t\r") + 1);
  return s;
}

/// "palm [N]" → ("palm", "N").
std::pair<std::string, std::string> split_header(std::string cell) {
  cell = trim(cell);
  std::string unit;
  if (const auto open = cell.rfind('['); open != std::string::npos && cell.back() == ']') {
    unit = trim(cell.substr(open + 1, cell.size() - open - 2));
    cell = trim(cell.substr(0, open));
  }
  return {cell, unit};
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

/// The factor to SI of a CSV header's unit, for the column at `where`: the unit is checked as the
/// study's units are, but a refusal does not quote it (a CSV may be any file the user points at).
double csv_unit_factor(const std::string& unit, Dimension d, const std::string& where) {
  try {
    return unit_factor(unit, d, where);
  } catch (const std::invalid_argument&) {
    throw InputError(fmt::format("{}: the unit in brackets is not a unit of {}; expected {}", where, dimension_name(d), accepted_units(d)));
  }
}

/// The largest magnitude a measured value may have, in SI units: no gripper's force, travel or
/// angle comes near it, and beyond it the fit's residuals overflow.
constexpr double largest_measurement = 1e6;

Dimension sensor_dimension(reduction::SensorKind k) {
  switch (k) {
    case reduction::SensorKind::slider_position:
      return Dimension::length;
    case reduction::SensorKind::hinge_angle:
      return Dimension::angle;
    default:
      return Dimension::force;
  }
}

/// A measured curve file: a header naming the columns (f_a, and optionally f_ex, f_ey, further
/// actuators by name; then contacts and sensors of the gripper by name, each with an optional
/// [unit]) and one row of numbers per load.
CurveTarget read_curve(const std::string& path, const Study& s, const reduction::Mechanism& layout, const blm::ParamVector& x,
                       double weight) {
  const std::string text = read_input_file(path, "a calibration curve (CSV)");
  CurveTarget c;
  c.name = std::filesystem::path(path).filename().string();
  c.x = x;
  c.weight = weight;
  std::vector<std::string> header;
  std::vector<int> input_of;   // per file column: index in u, or −1
  std::vector<double> factor;  // per file column: to SI
  std::vector<int> output_of;  // per file column: index in c.columns, or −1
  std::vector<std::vector<double>> rows;
  std::size_t line_no = 0;
  std::string line;
  std::istringstream in(text);
  auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}:{}: {}", path, line_no, what)); };
  std::vector<std::string> input_names{"f_ex", "f_ey", "f_a"};
  for (const auto& a : layout.more_actuators) input_names.push_back(a.name);
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split_csv_line(line);
    if (header.empty()) {
      for (const auto& cell : cells) {
        const auto [name, unit] = split_header(cell);
        const std::size_t column = header.size() + 1;
        if (const auto seen = std::find(header.begin(), header.end(), name); seen != header.end())
          fail(fmt::format("column {} repeats column {} ({}); each input, contact and sensor has one column", column,
                           seen - header.begin() + 1, name));
        header.push_back(name);
        const auto in_it = std::find(input_names.begin(), input_names.end(), name);
        if (in_it != input_names.end()) {
          input_of.push_back(static_cast<int>(in_it - input_names.begin()));
          output_of.push_back(-1);
          factor.push_back(unit.empty() ? 1.0
                                        : csv_unit_factor(unit, Dimension::force, fmt::format("{}: column {} ({})", path, column, name)));
          continue;
        }
        input_of.push_back(-1);
        CurveTarget::Column col;
        col.name = name;
        Dimension d = Dimension::force;
        bool found = false;
        for (std::size_t i = 0; i < layout.contacts.size() && !found; ++i)
          if (layout.contacts[i].name == name) col.contact = true, col.index = static_cast<int>(i), found = true;
        for (std::size_t i = 0; i < layout.sensors.size() && !found; ++i)
          if (layout.sensors[i].name == name) {
            col.contact = false, col.index = static_cast<int>(i), found = true;
            d = sensor_dimension(layout.sensors[i].kind);
            if (layout.sensors[i].kind == reduction::SensorKind::strain_gauge && !unit.empty())
              fail(fmt::format("column \"{}\" is a strain (dimensionless); write it without a unit", name));
          }
        if (!found) {
          std::string known;
          for (const auto& n : input_names) known += (known.empty() ? "" : ", ") + n;
          for (const auto& k : layout.contacts) known += ", " + k.name;
          for (const auto& k : layout.sensors) known += ", " + k.name;
          fail(fmt::format("column {} of the header is not an input, contact or sensor of the gripper; columns may be: {}", column, known));
        }
        factor.push_back(unit.empty() ? 1.0 : csv_unit_factor(unit, d, fmt::format("{}: column {} ({})", path, column, name)));
        output_of.push_back(static_cast<int>(c.columns.size()));
        c.columns.push_back(col);
      }
      if (std::find(header.begin(), header.end(), "f_a") == header.end())
        fail("the header has no f_a column (the actuator force of each row, N)");
      if (c.columns.empty()) fail("the header names no contact or sensor column to fit");
      continue;
    }
    if (cells.size() != header.size()) fail(fmt::format("{} values; the header has {} columns", cells.size(), header.size()));
    std::vector<double> row;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const auto v = strict_number(cells[j]);
      if (!v) fail(fmt::format("column {} ({}): not a number", j + 1, header[j]));
      if (!(std::abs(*v * factor[j]) <= largest_measurement))
        fail(fmt::format("column {} ({}): out of range; expected a magnitude up to {:g} in SI units (N, m, rad)", j + 1, header[j],
                         largest_measurement));
      row.push_back(*v * factor[j]);
    }
    rows.push_back(row);
  }
  if (header.empty()) throw InputError(path + ": empty; expected a header (f_a [N], contact or sensor names) and rows");
  if (rows.empty()) throw InputError(path + ": no rows of numbers after the header");
  c.measured.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(c.columns.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    blm::InputVector u = s.u_nominal;
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (input_of[j] >= 0) u(input_of[j]) = rows[i][j];
      if (output_of[j] >= 0) c.measured(static_cast<Eigen::Index>(i), output_of[j]) = rows[i][j];
    }
    c.inputs.push_back(u);
  }
  // each column's residual in units of its own spread: forces and angles weigh alike
  for (std::size_t j = 0; j < c.columns.size(); ++j) {
    const double rms = std::sqrt(c.measured.col(static_cast<Eigen::Index>(j)).squaredNorm() / static_cast<double>(rows.size()));
    c.columns[j].sigma = rms > 0.0 ? rms : 1.0;
  }
  return c;
}

/// Measured pull-out forces: a header "f_a [N], pullout [N]" (units optional, forces) and a row per
/// actuator force.
/// A CSV column a reader needs: its name in the header ("name [unit]") and its dimension (none: a
/// plain number, no unit).
struct CsvColumn {
  std::string name;
  std::optional<Dimension> dimension;
};

/// The rows of the CSV at `path` (`what` in messages), each value in SI in the order of
/// `columns`, whose header must name each once; and the line of each row. Comments (#) and blank
/// lines are skipped.
std::pair<std::vector<std::vector<double>>, std::vector<std::size_t>> read_csv_columns(const std::string& path, const std::string& what,
                                                                                       const std::vector<CsvColumn>& columns) {
  const std::string text = read_input_file(path, what + " (CSV)");
  std::string names, header;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    names += (k == 0 ? "" : k + 1 == columns.size() ? " and " : ", ") + columns[k].name;
    header += (k ? ", " : "") + columns[k].name + (columns[k].dimension ? " [" + si_unit(*columns[k].dimension) + "]" : "");
  }
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0, width = 0;
  std::vector<int> at(columns.size(), -1);  // each column's place in the file
  std::vector<double> factor(columns.size(), 1.0);
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> lines;
  auto fail = [&](const std::string& m) { throw InputError(fmt::format("{}:{}: {}", path, line_no, m)); };
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = split_csv_line(line);
    if (width == 0) {
      width = cells.size();
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const auto [name, unit] = split_header(cells[j]);
        const auto k = static_cast<std::size_t>(
            std::find_if(columns.begin(), columns.end(), [&](const CsvColumn& c) { return c.name == name; }) - columns.begin());
        if (k == columns.size()) fail(fmt::format("column {} of the header is not valid; {} has the columns {}", j + 1, what, names));
        if (at[k] >= 0) fail(fmt::format("column {} repeats column {} ({}); {} has one of each", j + 1, at[k] + 1, name, what));
        at[k] = static_cast<int>(j);
        if (columns[k].dimension && !unit.empty())
          factor[k] = csv_unit_factor(unit, *columns[k].dimension, fmt::format("{}: column {} ({})", path, j + 1, name));
      }
      if (std::find(at.begin(), at.end(), -1) != at.end()) fail("the header needs the columns " + header);
      continue;
    }
    if (cells.size() != width) fail(fmt::format("{} values; the header has {} columns", cells.size(), width));
    std::vector<double> row;
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const auto j = static_cast<std::size_t>(at[k]);
      const auto x = strict_number(cells[j]);
      if (!x) fail(fmt::format("column {} ({}): not a number", j + 1, columns[k].name));
      const double v = *x * factor[k];
      if (!(std::abs(v) <= largest_measurement))
        fail(fmt::format("column {} ({}): out of range; expected {} up to {:g}{}", j + 1, columns[k].name,
                         columns[k].dimension ? "a " + dimension_name(*columns[k].dimension) : std::string("a number"), largest_measurement,
                         columns[k].dimension ? " " + si_unit(*columns[k].dimension) : ""));
      row.push_back(v);
    }
    rows.push_back(std::move(row));
    lines.push_back(line_no);
  }
  if (width == 0) throw InputError(fmt::format("{}: empty; expected a header ({}) and rows", path, header));
  if (rows.empty()) throw InputError(path + ": no rows of numbers after the header");
  return {rows, lines};
}

PullOutTarget read_pull_out(const std::string& path, double weight) {
  PullOutTarget t;
  t.name = std::filesystem::path(path).filename().string();
  t.weight = weight;
  for (const auto& row : read_csv_columns(path, "a pull-out curve", {{"f_a", Dimension::force}, {"pullout", Dimension::force}}).first) {
    t.actuator.push_back(row[0]);
    t.measured.push_back(row[1]);
  }
  return t;
}

/// Measured leaves: columns hinge, leaf, thickness and sigma, each reading of a TFCH hinge of
/// the study and its leaf 1..3.
ThicknessTarget read_thicknesses(const std::string& path, const Study& study, double weight) {
  ThicknessTarget t;
  t.name = std::filesystem::path(path).filename().string();
  t.weight = weight;
  const auto [rows, lines] =
      read_csv_columns(path, "a table of leaf thicknesses",
                       {{"hinge", std::nullopt}, {"leaf", std::nullopt}, {"thickness", Dimension::length}, {"sigma", Dimension::length}});
  std::string ids;
  for (const auto& h : study.hinges) ids += (ids.empty() ? "" : ", ") + std::to_string(h.id);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    auto fail = [&](const std::string& m) { throw InputError(fmt::format("{}:{}: {}", path, lines[i], m)); };
    const bool hinge_known = std::any_of(study.hinges.begin(), study.hinges.end(), [&](const auto& h) { return h.id == row[0]; });
    if (!hinge_known) fail(fmt::format("hinge {:g} is not a TFCH hinge of the study; its hinges: {}", row[0], ids));
    if (row[1] != 1.0 && row[1] != 2.0 && row[1] != 3.0)
      fail(fmt::format("leaf {:g} is not valid; expected 1 (the middle leaf), 2 (outer, +z) or 3 (outer, -z)", row[1]));
    if (!(row[2] > 0.0)) fail(fmt::format("thickness {:g} mm is not valid; expected a thickness > 0", row[2] * 1e3));
    if (!(row[3] > 0.0)) fail(fmt::format("sigma {:g} mm is not valid; expected the reading's standard deviation > 0", row[3] * 1e3));
    t.readings.push_back({static_cast<int>(row[0]), static_cast<int>(row[1]), row[2], row[3]});
  }
  return t;
}

}  // namespace

CalibrationSetup read_calibration_setup(const Study& study, const std::string& toml_text, const std::string& source_name,
                                        const std::string& study_path) {
  const auto shared = std::make_shared<StudyDocument>(toml_text, source_name);
  StudyDocument& doc = *shared;
  const std::string& source = doc.source();
  const toml::table root = parse_command_toml(toml_text, source);
  const toml::node* node = root.get("calibrate");
  if (!node || !node->is_table())
    throw InputError(source +
                     ": calibrate: missing; a study to calibrate needs a [calibrate] table with [[calibrate.free]] values and "
                     "[[calibrate.data]] (docs/validation.md)");
  const Section top(*node->as_table(), "calibrate", source, {"max_iterations", "derivatives", "free", "data", "objects"});
  CalibrationSetup out;
  out.doc = shared;
  out.problem.max_iterations = static_cast<int>(top.number("max_iterations", 60));
  if (out.problem.max_iterations < 1 || out.problem.max_iterations > 10000)
    top.fail(top.find("max_iterations"), "max_iterations", fmt::format("{} is not valid; expected 1..10000", out.problem.max_iterations));
  if (const toml::node* d = top.find("derivatives")) {
    const std::string kind = top.string("derivatives");
    if (kind == "differences")
      out.problem.derivatives = CalibrationProblem::Derivatives::differences;
    else if (kind != "implicit")
      top.fail(d, "derivatives", "\"" + kind + "\" is not valid; expected \"implicit\" (the default) or \"differences\"");
  }

  const auto free = entries(top, "free", source, {"key", "min", "max", "prior", "prior_sigma"});
  if (free.empty()) top.fail(nullptr, "free", "missing; name at least one study value to fit ([[calibrate.free]] key = …)");
  std::set<std::string> keys;
  for (const auto& f : free) {
    FreeValue v;
    DocumentValue dv;
    std::tie(v.key, dv) = f.study_value(doc.lookup(), keys, "free");
    v.unit = dv.unit;
    v.start = dv.value;
    const auto lo = f.value_in("min", dv), hi = f.value_in("max", dv);
    if (!lo || !hi) f.fail(nullptr, lo ? "max" : "min", "missing; every free value needs its bounds min and max");
    v.lower = *lo;
    v.upper = *hi;
    if (!(v.lower < v.upper))
      f.fail(f.find("max"), "max", fmt::format("{:g} {} is not above min {:g} {}", v.upper, v.unit, v.lower, v.unit));
    if (!(v.start >= v.lower && v.start <= v.upper))
      f.fail(f.find("min"), "min",
             fmt::format("the bounds [{:g}, {:g}] {} exclude the study's value {:g} {} of {} (the fit starts there)", v.lower, v.upper,
                         v.unit, v.start, v.unit, v.key));
    v.prior_mean = f.value_in("prior", dv);
    v.prior_sigma = f.value_in("prior_sigma", dv);
    if (v.prior_mean.has_value() != v.prior_sigma.has_value())
      f.fail(nullptr, v.prior_mean ? "prior_sigma" : "prior", "missing; a prior needs both its mean (prior) and prior_sigma");
    if (v.prior_sigma && !(*v.prior_sigma > 0.0))
      f.fail(f.find("prior_sigma"), "prior_sigma", fmt::format("{:g} {} is not valid; expected > 0", *v.prior_sigma, v.unit));
    out.problem.free.push_back(v);
    out.values.push_back(dv);
  }

  const reduction::Mechanism layout = layout_mechanism(study);
  std::map<std::string, blm::ParamVector> objects{{"nominal", study.x_bar}};
  for (const auto& o : entries(top, "objects", source, {"name", "x"})) {
    const std::string name = o.string("name");
    if (objects.count(name)) o.fail(o.find("name"), "name", "\"" + name + "\" is used twice (\"nominal\" is x̄)");
    const toml::node* x = o.find("x");
    if (!x) o.fail(nullptr, "x", "missing; expected the object's parameters, e.g. { unit = \"mm\", values = [...] }");
    const toml::table* q = x->as_table();
    const toml::array* vals = q ? q->get_as<toml::array>("values") : nullptr;
    const auto unit = q ? q->get_as<std::string>("unit") : nullptr;
    if (!vals || !unit) o.fail(x, "x", "expected { unit = \"mm\", values = [...] }");
    const double factor = unit_factor(unit->get(), Dimension::length, o.field("x.unit"));
    if (static_cast<Eigen::Index>(vals->size()) != study.x_bar.size())
      o.fail(x, "x", fmt::format("{} values given; the study's object has {} parameters", vals->size(), study.x_bar.size()));
    blm::ParamVector v(study.x_bar.size());
    for (std::size_t i = 0; i < vals->size(); ++i) {
      const auto d = vals->get(i)->value<double>();
      if (!d || !std::isfinite(*d)) o.fail(x, "x", fmt::format("values[{}] is not a number", i + 1));
      v(static_cast<Eigen::Index>(i)) = *d * factor;
    }
    objects[name] = v;
  }

  const auto data = entries(top, "data", source, {"kind", "file", "matrices", "weights", "object", "weight"});
  if (data.empty()) top.fail(nullptr, "data", "missing; give at least one [[calibrate.data]] (matrices, curves, pullout or thickness)");
  for (const auto& d : data) {
    const std::string kind = d.string("kind");
    const std::string file = kind == "table-iv" ? d.string("file", std::string("thesis")) : d.string("file");
    if (kind == "matrices") {
      for (const char* k : {"object", "weight"})
        if (d.find(k)) d.fail(d.find(k), k, "not used by kind \"matrices\" (its weights are per matrix)");
      const blm::BlmModel m = file == "thesis" ? load_dataset("thesis") : load_dataset(beside(study_path, file).string());
      std::vector<std::string> names{"f_bar", "J_f", "L_f", "J_s"};
      if (const toml::node* n = d.find("matrices")) {
        const toml::array* a = n->as_array();
        if (!a || a->empty()) d.fail(n, "matrices", "expected a list such as [\"f_bar\", \"J_f\", \"L_f\", \"J_s\"]");
        names.clear();
        for (std::size_t i = 0; i < a->size(); ++i) {
          const auto s = a->get(i)->value<std::string>();
          if (!s) d.fail(n, "matrices", "expected strings");
          try {
            (void)blm_matrix(m, *s);
          } catch (const InputError&) {
            d.fail(n, "matrices", "\"" + *s + "\" is not valid; expected f_bar, J_f, H_f, L_f, s_bar or J_s");
          }
          names.push_back(*s);
        }
      }
      std::vector<double> weights(names.size(), 1.0);
      if (const toml::node* n = d.find("weights")) {
        const toml::array* a = n->as_array();
        if (!a || a->size() != names.size()) d.fail(n, "weights", fmt::format("expected {} numbers, one per matrix", names.size()));
        for (std::size_t i = 0; i < a->size(); ++i) {
          const auto w = a->get(i)->value<double>();
          if (!w || !(*w >= 0.0) || !std::isfinite(*w)) d.fail(n, "weights", "expected numbers ≥ 0");
          weights[i] = *w;
        }
      }
      if (m.x_bar.size() != study.x_bar.size() || m.u_bar.size() != study.u_nominal.size())
        d.fail(d.find("file"), "file",
               fmt::format("\"{}\" has {} object parameters and {} inputs; the study has {} and {}", file, m.x_bar.size(), m.u_bar.size(),
                           study.x_bar.size(), study.u_nominal.size()));
      for (std::size_t i = 0; i < names.size(); ++i) out.problem.matrices.push_back({names[i], blm_matrix(m, names[i]), weights[i]});
      out.data_files.push_back(file);
    } else if (kind == "curves") {
      for (const char* k : {"matrices", "weights"})
        if (d.find(k)) d.fail(d.find(k), k, "not used by kind \"curves\"");
      const std::string object = d.string("object", std::string("nominal"));
      const auto it = objects.find(object);
      if (it == objects.end()) {
        std::string known;
        for (const auto& [k, v] : objects) known += (known.empty() ? "" : ", ") + k;
        d.fail(d.find("object"), "object", "\"" + object + "\" is not an object of the calibration; objects: " + known);
      }
      const double w = d.number("weight", 1.0);
      if (!(w >= 0.0)) d.fail(d.find("weight"), "weight", "expected a number ≥ 0");
      out.problem.curves.push_back(read_curve(beside(study_path, file).string(), study, layout, it->second, w));
      out.data_files.push_back(file);
    } else if (kind == "pullout") {
      for (const char* k : {"matrices", "weights", "object"})
        if (d.find(k)) d.fail(d.find(k), k, "not used by kind \"pullout\" (the nominal object is pulled)");
      const double w = d.number("weight", 1.0);
      if (!(w >= 0.0)) d.fail(d.find("weight"), "weight", "expected a number ≥ 0");
      out.problem.pull_outs.push_back(read_pull_out(beside(study_path, file).string(), w));
      out.data_files.push_back(file);
    } else if (kind == "table-iv") {
      for (const char* k : {"matrices", "weights", "object"})
        if (d.find(k)) d.fail(d.find(k), k, "not used by kind \"table-iv\" (the thesis's three objects)");
      if (file != "thesis")
        d.fail(d.find("file"), "file", "\"" + file + "\" is not valid; kind \"table-iv\" takes the thesis's Table IV (\"thesis\")");
      const double w = d.number("weight", 1.0);
      if (!(w >= 0.0)) d.fail(d.find("weight"), "weight", "expected a number ≥ 0");
      out.problem.control_experiments.push_back({"Table IV", w});
      out.data_files.push_back("thesis Table IV");
    } else if (kind == "thickness") {
      for (const char* k : {"matrices", "weights", "object"})
        if (d.find(k)) d.fail(d.find(k), k, "not used by kind \"thickness\" (each reading has its own sigma)");
      const double w = d.number("weight", 1.0);
      if (!(w >= 0.0)) d.fail(d.find("weight"), "weight", "expected a number ≥ 0");
      out.problem.thicknesses.push_back(read_thicknesses(beside(study_path, file).string(), study, w));
      out.data_files.push_back(file);
    } else {
      d.fail(d.find("kind"), "kind",
             "\"" + kind +
                 "\" is not valid; expected \"matrices\" (a dataset), \"curves\" (a CSV of loads), \"pullout\" (a CSV of pull-out "
                 "forces), \"thickness\" (a CSV of measured leaves) or \"table-iv\" (the thesis's control experiments)");
    }
  }
  std::vector<StudyVariation::Value> free_keys;
  for (const auto& x : out.problem.free) free_keys.push_back({x.key, x.unit});
  const auto variation = std::make_shared<const StudyVariation>(doc.study(), free_keys, "calibrate.free");
  out.problem.study_at = [variation](const Eigen::VectorXd& v) { return variation->at(std::vector<double>(v.begin(), v.end())); };
  return out;
}

std::string calibrated_study_text(const CalibrationSetup& setup, const CalibrationResult& r) {
  const auto& free = setup.problem.free;
  for (std::size_t i = 0; i < free.size(); ++i) setup.doc->set(free[i].key, r.values(static_cast<Eigen::Index>(i)));
  const std::string calibrated = setup.doc->text(10);
  // it must read back as the fitted study: the written values, every check of a study
  StudyDocument back(calibrated, "calibrated study");
  for (std::size_t i = 0; i < free.size(); ++i) {
    const double got = back.value(free[i].key, free[i].key).value, want = r.values(static_cast<Eigen::Index>(i));
    if (!(std::abs(got - want) <= 1e-8 * std::max(std::abs(want), 1e-12)))
      throw std::logic_error(fmt::format("calibrate: the calibrated study reads {} = {:g}, not the fitted {:g}", free[i].key, got, want));
  }
  (void)back.study();
  return calibrated;
}

}  // namespace flexgrip::study
