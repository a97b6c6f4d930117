#pragma once
/// @file `flexgrip run`: the whole study — hinges (2-D and 3-D FEM) → creep → PRBM and
/// regenerated BLM → sensor selection → control → figures — into one folder with report.md, a
/// self-contained report.html, the data behind every table, the hinges' .vtu files and a
/// manifest.json. Expensive stages are cached by a SHA-256 of their inputs; the folder appears
/// complete or not at all (docs/run.md).

#include "app/commands.hpp"
#include "study/run.hpp"

#include <string>

namespace flexgrip::app {

struct RunArgs {
  std::string study;      ///< study file (positional); empty = --study or the embedded default
  bool no_cache = false;  ///< recompute every stage (the cache is still refreshed)
  std::string cache_dir;  ///< default $XDG_CACHE_HOME/flexgrip or ~/.cache/flexgrip
  std::string stages;     ///< comma-separated subset of the stages; empty = all
};

using study::run_stage_names;  // the stages in the order they run (study/run.hpp)

/// Runs the study into ctx.global.out_dir (default "flexgrip-out"). A stage that fails leaves
/// nothing behind and is named in the error (std::invalid_argument → exit 3, IoError → 6,
/// a stage that does not converge → 4).
[[nodiscard]] ExitCode run_whole_study(Context& ctx, const RunArgs& args);

}  // namespace flexgrip::app
