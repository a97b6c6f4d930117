// Flop rates on this machine (issue 17): OpenBLAS's dgemm on one and two threads, and CHOLMOD's
// supernodal factorisation of the 3-D hinge tangent (hinge 1, 10×8×2 T10, 14 540 DOFs) as the
// hinge analysis runs it (one thread, OpenMP serialised). Figures go to docs/performance.md.
//   ./build/bench/bench_flops
#include "fem/hinge_analysis.hpp"
#include "fem/material/neo_hookean.hpp"
#include "fem/rigid_block_problem.hpp"
#include "fem/threads.hpp"

#include <fmt/format.h>
#include <Eigen/CholmodSupport>

#include <algorithm>
#include <chrono>
#include <vector>

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);

using namespace flexgrip;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// Best of five n×n×n products, GFLOP/s.
double dgemm_rate(int n, int threads) {
  const fem::BlasThreads blas(threads);
  std::vector<double> a(static_cast<std::size_t>(n) * n, 1.0), b(a), c(a.size(), 0.0);
  const double one = 1.0, zero = 0.0;
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now();
    dgemm_("N", "N", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
    best = std::min(best, now() - t0);
  }
  return 2.0 * n * n * static_cast<double>(n) / best * 1e-9;
}

}  // namespace

int main() {
  for (int threads : {1, 2}) fmt::print("OpenBLAS dgemm 2000³, {} thread(s): {:.1f} GFLOP/s\n", threads, dgemm_rate(2000, threads));

  // the tangent of the unloaded 3-D hinge with the block free, as the condensation factorises it
  const auto law = std::make_shared<fem::NeoHookean>(fem::lame_parameters(1.42e9, 0.4));
  const fem::HingeAnalysisOptions o;
  const auto hinge = mesh::thesis_hinges()[0];
  const auto m = fem::hinge_mesh<3>(hinge, o);
  const fem::HyperelasticBody<3> body(m, law, o.mode);
  const fem::RigidBlockProblem<3> base(body, m, fem::hinge_boundary<3>(m, fem::BlockSupport::free, 0.0, 0.0));
  const auto free = base.with_free_block(0);
  fem::SparseMatrix H;
  free.hessian_lower(Eigen::VectorXd::Zero(free.size()), 1.0, H);
  const fem::SerialOpenMp serial;
  const fem::BlasThreads blas(1);
  Eigen::CholmodDecomposition<fem::SparseMatrix, Eigen::Lower> llt;
  llt.cholmod().final_ll = 1;
  llt.analyzePattern(H);
  const double flop = llt.cholmod().fl, lnz = llt.cholmod().lnz;
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now();
    llt.factorize(H);
    best = std::min(best, now() - t0);
  }
  fmt::print(
      "CHOLMOD factorisation of the 3-D tangent ({} unknowns, {:.3g} nonzeros in L, {:.3g} flop): best of 5 {:.1f} ms, "
      "{:.1f} GFLOP/s on one thread\n",
      free.size(), lnz, flop, 1e3 * best, flop / best * 1e-9);
}
