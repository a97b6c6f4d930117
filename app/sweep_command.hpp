#pragma once
/// @file `flexgrip sweep`: the study's [sweep] table (or a sweep file's) read, its cases run
/// through the study library (study/sweep.hpp) on threads or MPI ranks, each case cached by the
/// hash of its inputs, and the table, plots and summary written (docs/design.md).

#include "app/commands.hpp"

#include <string>

namespace flexgrip::app {

struct SweepArgs {
  std::string sweep_file;     ///< a TOML file with a [sweep] table; empty: the study's own
  int threads = 0;            ///< cases at once without MPI; 0: one per core
  std::string cache_dir;      ///< where solved cases are kept; empty: the default cache folder
  bool no_cache = false;      ///< solve every case again (and refresh the cache)
  bool rerun_failed = false;  ///< solve again the cases whose cached result is a failure (the others come from the cache)
  /// "K/N": solve only the cases i with i mod N = K (0-based) into the cache and write no table
  /// (a Slurm job array's task; a last run without a slice gathers them). Empty: every case.
  std::string slice;
};

/// Runs the sweep. Under `mpirun` (a build with MPI) rank 0 hands cases to the other ranks as
/// they finish and writes the files; the others write nothing.
[[nodiscard]] ExitCode run_sweep(Context& ctx, const SweepArgs& a);

}  // namespace flexgrip::app
