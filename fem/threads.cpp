#include "fem/threads.hpp"

#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <thread>

namespace flexgrip::fem {

SerialOpenMp::SerialOpenMp() : previous_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
SerialOpenMp::~SerialOpenMp() { omp_set_max_active_levels(previous_); }

namespace {
// looked up at run time: libblas.so.3 is a Debian alternative and may be the reference BLAS
using SetThreads = void (*)(int);
using GetThreads = int (*)();
SetThreads openblas_set() { return reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")); }
GetThreads openblas_get() { return reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads")); }
}  // namespace

BlasThreads::BlasThreads(int threads) {
  const SetThreads set = openblas_set();
  const GetThreads get = openblas_get();
  if (set == nullptr || get == nullptr) return;
  previous_ = get();
  set(std::max(1, threads));
}

BlasThreads::~BlasThreads() {
  if (previous_ > 0) openblas_set()(previous_);
}

int default_solve_threads() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

}  // namespace flexgrip::fem
