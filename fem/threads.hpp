#pragma once
/// @file Thread use of the linear algebra under the solver.
///
/// Two measured facts on the 2-core reference machine (docs/performance.md): Debian's CHOLMOD
/// opens an OpenMP team of 4 (a compile-time constant) for the copy loops of every supernode,
/// and OpenBLAS adds its own threads; together they spend more time in futex waits than in
/// arithmetic (a 3-D hinge sweep runs 2.1× faster single-threaded). flexgrip therefore factorises
/// in one thread and gets its parallelism from independent solves (hinges) instead.

namespace flexgrip::fem {

/// While alive, OpenMP parallel regions started from the calling thread (CHOLMOD's) run with a
/// team of one. Restores the previous setting on destruction.
class SerialOpenMp {
 public:
  SerialOpenMp();
  ~SerialOpenMp();
  SerialOpenMp(const SerialOpenMp&) = delete;
  SerialOpenMp& operator=(const SerialOpenMp&) = delete;

 private:
  int previous_;
};

/// While alive, OpenBLAS uses `threads` threads (a process-wide setting, restored on
/// destruction). Does nothing when the BLAS in use is not OpenBLAS.
class BlasThreads {
 public:
  explicit BlasThreads(int threads);
  ~BlasThreads();
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;
  /// Threads OpenBLAS used before, 0 when the BLAS is not OpenBLAS.
  [[nodiscard]] int previous() const { return previous_; }

 private:
  int previous_ = 0;
};

/// Worker threads for independent solves: the hardware's cores, at least 1.
[[nodiscard]] int default_solve_threads();

}  // namespace flexgrip::fem
