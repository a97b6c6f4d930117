#pragma once
/// @file The [sweep] table of a study (or a sweep file's) read into a plan and its options on
/// the study's keyed document, and what the sweep's table of cases is read by: metric columns,
/// rankings and the Pareto front (`flexgrip sweep`, docs/design.md).

#include "study/study_document.hpp"
#include "study/sweep.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

/// A Pareto axis: a metric column (by its name with or without the unit) and whether more is better.
struct ParetoAxis {
  std::string metric;
  bool maximise = true;
};

struct SweepSetup {
  SweepPlan plan;
  SweepOptions options;                ///< options.classify is the caller's (the command line's exit codes)
  std::vector<ParetoAxis> pareto;      ///< two axes or none
  std::optional<double> case_timeout;  ///< s a rank may take over one case; empty: from the cases' measured cost
};

/// The [sweep] table of `table_text` (the study's own text or a sweep file's; `table_source`
/// names it in errors), each swept key a value of the study `doc` in its unit. Throws InputError
/// naming sweep.KEY and file:line for what it refuses.
[[nodiscard]] SweepSetup read_sweep_setup(const std::string& table_text, const std::string& table_source, const StudyDocument& doc);

/// The metric columns of the cases, in the order they first appear.
[[nodiscard]] std::vector<std::string> metric_columns(const std::vector<SweepCase>& cases);

/// A case's value of the column `name` (with its unit), when it has one.
[[nodiscard]] std::optional<double> metric(const SweepCase& c, const std::string& name);

/// The column a Pareto axis names: exactly, or its name without the unit. Throws InputError
/// ("sweep.pareto") listing the columns there are.
[[nodiscard]] std::string resolve_column(const std::vector<std::string>& columns, const std::string& name);

/// Whether more (true) or less (false) of a column is the better design; empty: not a ranking.
[[nodiscard]] std::optional<bool> ranking(const std::string& column);

/// Indices of the cases on the Pareto front of columns a and b (each maximised or minimised);
/// a case without either value is not on it.
[[nodiscard]] std::vector<std::size_t> pareto_front(const std::vector<SweepCase>& cases, const std::string& a, bool max_a,
                                                    const std::string& b, bool max_b);

}  // namespace flexgrip::study
