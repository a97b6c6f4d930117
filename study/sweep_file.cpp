#include "study/sweep_file.hpp"

#include "errors/errors.hpp"
#include "study/toml_section.hpp"
#include "study/units.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace flexgrip::study {

namespace {

/// The value of a [[sweep.parameters]] entry's `key` in the parameter's unit.
double value_of(const Section& p, const toml::node* n, const std::string& key, const DocumentValue& like) {
  if (!like.dimension) {
    if (!n->is_number()) p.fail(n, key, "expected a number (the value is dimensionless)");
    return n->is_integer() ? static_cast<double>(n->as_integer()->get()) : n->as_floating_point()->get();
  }
  if (!n->is_string())
    p.fail(n, key, fmt::format("expected a {} with its unit, e.g. \"1 {}\"", dimension_name(*like.dimension), like.unit));
  try {
    return parse_quantity(n->as_string()->get(), *like.dimension, p.field(key)) / find_unit(like.unit)->factor;
  } catch (const InputError& e) {
    p.fail(n, key, e.detail());
  }
}

SweepSetup read_sweep_table(const toml::table& root, const std::string& source, const StudyDocument& doc) {
  const toml::node* node = root.get("sweep");
  if (!node || !node->is_table())
    throw InputError(source +
                     ": sweep: missing; a sweep needs a [sweep] table with [[sweep.parameters]] and metrics (docs/design.md), in the "
                     "study or in --sweep FILE");
  const Section top(*node->as_table(), "sweep", source,
                    {"design", "cases", "seed", "metrics", "hinge_model", "grasp_samples", "pareto", "parameters", "case_timeout"});
  SweepSetup out;
  const std::string design = top.string("design", "grid");
  if (design == "grid")
    out.plan.design = SweepDesign::grid;
  else if (design == "latin_hypercube")
    out.plan.design = SweepDesign::latin_hypercube;
  else if (design == "sobol")
    out.plan.design = SweepDesign::sobol;
  else
    top.fail(top.find("design"), "design", "\"" + design + "\" is not valid; expected \"grid\", \"latin_hypercube\" or \"sobol\"");
  const double cases = top.number("cases", 0.0);
  if (out.plan.design != SweepDesign::grid && (cases != std::round(cases) || cases < 1 || cases > 1e7))
    top.fail(top.find("cases"), "cases", fmt::format("{:g} is not valid; a sampled design needs an integer count 1..10⁷", cases));
  if (out.plan.design == SweepDesign::grid && top.find("cases"))
    top.fail(top.find("cases"), "cases", "a grid's cases are every combination of the parameters; cases is for sampled designs");
  out.plan.cases = static_cast<int>(cases);
  const double seed = top.number("seed", 1.0);
  if (seed != std::round(seed) || seed < 0 || seed > 9e15) top.fail(top.find("seed"), "seed", "expected an integer ≥ 0");
  out.plan.seed = static_cast<std::uint64_t>(seed);
  const std::string hinge_model = top.string("hinge_model", "2d");
  if (hinge_model != "2d" && hinge_model != "3d")
    top.fail(top.find("hinge_model"), "hinge_model", "\"" + hinge_model + "\" is not valid; expected \"2d\" or \"3d\"");
  out.options.hinge_model = hinge_model == "3d" ? HingeModelKind::solid : HingeModelKind::plane;
  const double grasp = top.number("grasp_samples", 200.0);
  if (grasp != std::round(grasp) || grasp < 1 || grasp > 100000)
    top.fail(top.find("grasp_samples"), "grasp_samples", fmt::format("{:g} is not valid; expected an integer 1..100000", grasp));
  out.options.grasp_samples = static_cast<int>(grasp);
  DocumentValue seconds;
  seconds.unit = "s";
  seconds.dimension = Dimension::time;
  if (const auto t = top.value_in("case_timeout", seconds)) {
    if (!(*t >= 1.0 && *t <= 1e6))
      top.fail(top.find("case_timeout"), "case_timeout", fmt::format("{:g} s is not valid; expected 1 s to 1e6 s", *t));
    out.case_timeout = *t;
  }

  auto strings = [&](const char* key) {
    std::vector<std::string> v;
    const toml::node* n = top.find(key);
    if (!n) return v;
    const toml::array* a = n->as_array();
    if (!a) top.fail(n, key, "expected an array of strings");
    for (const auto& e : *a) {
      if (!e.is_string()) top.fail(&e, key, "expected an array of strings");
      v.push_back(e.as_string()->get());
    }
    return v;
  };
  out.options.metrics = strings("metrics");
  try {
    check_sweep_metrics(out.options.metrics, top.field("metrics"));
  } catch (const InputError& e) {
    top.fail(top.find("metrics"), "metrics", e.detail());
  }
  for (std::string p : strings("pareto")) {
    ParetoAxis axis;
    if (!p.empty() && (p[0] == '-' || p[0] == '+')) {
      axis.maximise = p[0] == '+';
      p.erase(0, 1);
    }
    axis.metric = p;
    out.pareto.push_back(axis);
  }
  if (!out.pareto.empty() && out.pareto.size() != 2)
    top.fail(top.find("pareto"), "pareto", "expected two metric columns, e.g. [\"pull_out\", \"-K0[3]\"] (− minimises)");
  for (const auto& axis : out.pareto) {
    // a column of the metrics asked for: "pull_out", "K0[3]", "least_strain_margin", …
    const std::string base = axis.metric.substr(0, axis.metric.find_first_of("[ "));
    const auto& m = out.options.metrics;
    const bool asked = std::find(m.begin(), m.end(), base) != m.end() ||
                       (base == "least_strain_margin" && std::find(m.begin(), m.end(), "strain_margin") != m.end());
    if (!asked)
      top.fail(top.find("pareto"), "pareto",
               fmt::format("\"{}\" is not valid; it is not a column of this sweep's metrics ({})", axis.metric, fmt::join(m, ", ")));
  }

  const auto params = entries(top, "parameters", source, {"key", "values", "min", "max", "count", "distribution", "mean", "sigma"});
  if (params.empty()) top.fail(nullptr, "parameters", "missing; name at least one study value to sweep ([[sweep.parameters]] key = …)");
  std::set<std::string> keys;
  for (const auto& p : params) {
    SweepParameter sp;
    DocumentValue like;
    std::tie(sp.key, like) = p.study_value(doc.lookup(), keys, "swept");
    sp.unit = like.unit;
    const std::string dist = p.string("distribution", "");
    if (const toml::node* v = p.find("values")) {
      if (p.find("min") || p.find("max") || p.find("count") || !dist.empty())
        p.fail(v, "values", "give a list (values), a range (min, max, count) or a distribution, not several");
      const toml::array* a = v->as_array();
      if (!a || a->empty()) p.fail(v, "values", "expected a non-empty array of values");
      for (const auto& e : *a) sp.values.push_back(value_of(p, &e, "values", like));
      sp.kind = SweepParameter::Kind::list;
    } else if (dist.empty() || dist == "uniform") {
      const toml::node* lo = p.find("min");
      const toml::node* hi = p.find("max");
      if (!lo || !hi) p.fail(nullptr, lo ? "max" : "min", "missing; a range needs min and max (and count in a grid), or give values");
      sp.lower = value_of(p, lo, "min", like);
      sp.upper = value_of(p, hi, "max", like);
      const std::string u = sp.unit.empty() ? "" : " " + sp.unit;
      if (!(sp.upper > sp.lower)) p.fail(hi, "max", fmt::format("{:g}{} is not above min {:g}{}", sp.upper, u, sp.lower, u));
      const bool grid = out.plan.design == SweepDesign::grid;
      if (dist.empty() && (grid || p.find("count"))) {
        // a range of count values; a sampled design picks among them
        const double count = p.number("count", 0.0);
        if (count != std::round(count) || count < 1 || count > 1e6)
          p.fail(p.find("count"), "count",
                 fmt::format("{:g} is not valid; a range {}needs an integer count 1..10⁶", count, grid ? "in a grid " : ""));
        sp.count = static_cast<int>(count);
        sp.kind = SweepParameter::Kind::range;
      } else {
        sp.kind = SweepParameter::Kind::uniform;  // min and max of a sampled design without a count
      }
    } else if (dist == "normal") {
      const toml::node* mean = p.find("mean");
      const toml::node* sigma = p.find("sigma");
      if (!mean || !sigma) p.fail(nullptr, mean ? "sigma" : "mean", "missing; a normal distribution needs mean and sigma");
      sp.lower = value_of(p, mean, "mean", like);
      sp.upper = value_of(p, sigma, "sigma", like);
      sp.kind = SweepParameter::Kind::normal;
    } else {
      p.fail(p.find("distribution"), "distribution", "\"" + dist + "\" is not valid; expected \"uniform\" or \"normal\"");
    }
    out.plan.parameters.push_back(sp);
  }
  return out;
}

}  // namespace

SweepSetup read_sweep_setup(const std::string& table_text, const std::string& table_source, const StudyDocument& doc) {
  return read_sweep_table(parse_command_toml(table_text, table_source), table_source, doc);
}

std::vector<std::string> metric_columns(const std::vector<SweepCase>& cases) {
  std::vector<std::string> cols;
  for (const auto& c : cases)
    for (const auto& [name, v] : c.metrics)
      if (std::find(cols.begin(), cols.end(), name) == cols.end()) cols.push_back(name);
  return cols;
}

std::optional<double> metric(const SweepCase& c, const std::string& name) {
  for (const auto& [n, v] : c.metrics)
    if (n == name) return v;
  return std::nullopt;
}

std::string resolve_column(const std::vector<std::string>& cols, const std::string& name) {
  for (const auto& c : cols)
    if (c == name || c.substr(0, c.find(" [")) == name) return c;
  std::string known;
  for (const auto& c : cols) known += (known.empty() ? "" : ", ") + c.substr(0, c.find(" ["));
  throw InputError("sweep.pareto", "\"" + name + "\"", "no such metric column in this sweep; the columns are " + known);
}

std::optional<bool> ranking(const std::string& column) {
  const std::string name = column.substr(0, column.find(" ["));
  if (name == "held" || name == "pull_out" || name == "acceleration" || name == "least_strain_margin" || name == "printed_held")
    return true;
  if (name == "creep_loss" || name == "reduction_error_max" || name == "design_rule_violations") return false;
  return std::nullopt;
}

std::vector<std::size_t> pareto_front(const std::vector<SweepCase>& cases, const std::string& a, bool max_a, const std::string& b,
                                      bool max_b) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto ai = metric(cases[i], a), bi = metric(cases[i], b);
    if (!ai || !bi) continue;
    const double xi = max_a ? *ai : -*ai, yi = max_b ? *bi : -*bi;
    bool dominated = false;
    for (std::size_t j = 0; j < cases.size() && !dominated; ++j) {
      const auto aj = metric(cases[j], a), bj = metric(cases[j], b);
      if (j == i || !aj || !bj) continue;
      const double xj = max_a ? *aj : -*aj, yj = max_b ? *bj : -*bj;
      dominated = xj >= xi && yj >= yi && (xj > xi || yj > yi);
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

}  // namespace flexgrip::study
