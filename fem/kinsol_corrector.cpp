#include "fem/kinsol_corrector.hpp"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <cmath>
#include <stdexcept>

namespace flexgrip::fem {

namespace {

struct Data {
  const NonlinearProblem* problem;
  double load;
  SparseMatrix H;
};

Eigen::Map<Eigen::VectorXd> view(N_Vector v) { return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))}; }

int residual(N_Vector u, N_Vector f, void* user) {
  auto* d = static_cast<Data*>(user);
  const Eigen::VectorXd q = view(u);
  if (!std::isfinite(d->problem->energy(q, d->load))) return 1;  // recoverable: step too long
  Eigen::VectorXd g;
  double scale;
  d->problem->gradient(q, d->load, g, scale);
  view(f) = g;
  return 0;
}

void silent(int, const char*, const char*, char*, void*) {}  // library code never prints

int jacobian(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  auto* d = static_cast<Data*>(user);
  const Eigen::VectorXd q = view(u);
  d->problem->hessian(q, d->load, d->H);
  const auto nnz = d->H.nonZeros();
  if (SUNSparseMatrix_NNZ(J) < nnz && SUNSparseMatrix_Reallocate(J, nnz) != 0) return -1;
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rows = SUNSparseMatrix_IndexValues(J);
  double* values = SUNSparseMatrix_Data(J);
  for (Eigen::Index c = 0; c <= d->H.cols(); ++c) colptr[c] = d->H.outerIndexPtr()[c];
  for (Eigen::Index k = 0; k < nnz; ++k) {
    rows[k] = d->H.innerIndexPtr()[k];
    values[k] = d->H.valuePtr()[k];
  }
  return 0;
}

}  // namespace

KinsolResult kinsol_correct(const NonlinearProblem& problem, Eigen::VectorXd& q, double load, double relative_tolerance,
                            int max_iterations) {
  KinsolResult out;
  const sunindextype n = problem.size();
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("KINSOL: cannot create a SUNDIALS context");
  Data data{&problem, load, {}};
  problem.hessian(q, load, data.H);  // pattern and size of the Jacobian
  Eigen::VectorXd g;
  double scale = 0.0;
  problem.gradient(q, load, g, scale);

  N_Vector u = N_VNew_Serial(n, ctx);
  N_Vector ones = N_VNew_Serial(n, ctx);
  view(u) = q;
  N_VConst(1.0, ones);
  SUNMatrix J = SUNSparseMatrix(n, n, data.H.nonZeros(), CSC_MAT, ctx);
  SUNLinearSolver LS = SUNLinSol_KLU(u, J, ctx);
  void* kmem = KINCreate(ctx);
  int flag = KINInit(kmem, residual, u);
  if (flag == KIN_SUCCESS) flag = KINSetErrHandlerFn(kmem, silent, nullptr);
  if (flag == KIN_SUCCESS) flag = KINSetUserData(kmem, &data);
  if (flag == KIN_SUCCESS) flag = KINSetLinearSolver(kmem, LS, J);
  if (flag == KIN_SUCCESS) flag = KINSetJacFn(kmem, jacobian);
  if (flag == KIN_SUCCESS) flag = KINSetMaxSetupCalls(kmem, 1);  // exact Newton
  if (flag == KIN_SUCCESS) flag = KINSetNumMaxIters(kmem, max_iterations);
  if (flag == KIN_SUCCESS) flag = KINSetFuncNormTol(kmem, relative_tolerance * std::max(scale, 1e-300));
  if (flag == KIN_SUCCESS) flag = KINSetScaledStepTol(kmem, 1e-14);
  if (flag == KIN_SUCCESS) flag = KINSol(kmem, u, KIN_LINESEARCH, ones, ones);
  out.flag = flag;
  out.converged = flag == KIN_SUCCESS || flag == KIN_INITIAL_GUESS_OK;
  long v = 0;
  KINGetNumNonlinSolvIters(kmem, &v);
  out.iterations = v;
  KINGetNumFuncEvals(kmem, &v);
  out.function_evaluations = v;
  if (out.converged) q = view(u);
  KINFree(&kmem);
  SUNLinSolFree(LS);
  SUNMatDestroy(J);
  N_VDestroy(u);
  N_VDestroy(ones);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace flexgrip::fem
