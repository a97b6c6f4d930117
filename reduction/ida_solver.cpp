#include "reduction/ida_solver.hpp"
#include "errors/errors.hpp"

#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace flexgrip::reduction::detail {

namespace {
/// IDA's error handler: the message is kept for the exception, never printed (one line on stderr).
void keep_message(int, const char*, const char*, char* message, void* data) { *static_cast<std::string*>(data) = message ? message : ""; }
}  // namespace

void IdaSolver::check(int flag, const char* what) const {
  if (flag >= 0) return;
  std::string detail = last_error_;
  std::replace(detail.begin(), detail.end(), '\n', ' ');
  while (!detail.empty() && detail.back() == ' ') detail.pop_back();
  throw flexgrip::NoConvergence(std::string("IDA: ") + what + " failed (flag " + std::to_string(flag) + ")" +
                                (detail.empty() ? "" : ": " + detail));
}

CscPattern csc_pattern(int n, SparsityPattern entries) {
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i);
  std::sort(entries.begin(), entries.end(),
            [](const auto& x, const auto& y) { return x.second != y.second ? x.second < y.second : x.first < y.first; });
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  CscPattern p;
  p.columns.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& [r, c] : entries) {
    p.rows.push_back(r);
    ++p.columns[static_cast<std::size_t>(c) + 1];
  }
  for (int c = 0; c < n; ++c) p.columns[static_cast<std::size_t>(c) + 1] += p.columns[static_cast<std::size_t>(c)];
  return p;
}

void store_jacobian(const Eigen::MatrixXd& dense, SUNMatrix J, const CscPattern& pattern) {
  if (SUNMatGetID(J) == SUNMATRIX_DENSE) {
    Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(J), dense.rows(), dense.cols()) = dense;  // column-major both
    return;
  }
  // IDA zeroes the whole sparse matrix, structure included, before each Jacobian: refill both
  sunindextype* cols = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rows = SUNSparseMatrix_IndexValues(J);
  sunrealtype* values = SUNSparseMatrix_Data(J);
  std::copy(pattern.columns.begin(), pattern.columns.end(), cols);
  std::copy(pattern.rows.begin(), pattern.rows.end(), rows);
  for (Eigen::Index c = 0; c < dense.cols(); ++c)
    for (sunindextype k = cols[c]; k < cols[c + 1]; ++k) values[k] = dense(rows[k], c);
}

IdaSolver::IdaSolver(int n, IDAResFn residual, IDALsJacFn jacobian, void* data, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0,
                     double rtol, double atol, long max_steps, IdaLinearSolver solver, const CscPattern* pattern)
    : n_(n) {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("IDA: SUNContext_Create failed");
  yy_ = N_VNew_Serial(n, ctx_);
  yp_ = N_VNew_Serial(n, ctx_);
  std::copy(y0.data(), y0.data() + n, N_VGetArrayPointer(yy_));
  std::copy(yp0.data(), yp0.data() + n, N_VGetArrayPointer(yp_));
  mem_ = IDACreate(ctx_);
  try {
    if (!mem_) throw std::runtime_error("IDA: IDACreate failed");
    check(IDASetErrHandlerFn(mem_, keep_message, &last_error_), "IDASetErrHandlerFn");
    if (solver == IdaLinearSolver::klu) {
      if (!jacobian || !pattern) throw std::runtime_error("IDA: KLU needs a Jacobian function and its pattern");
      nonzeros_ = static_cast<int>(pattern->rows.size());
      A_ = SUNSparseMatrix(n, n, nonzeros_, CSC_MAT, ctx_);
      std::copy(pattern->columns.begin(), pattern->columns.end(), SUNSparseMatrix_IndexPointers(A_));
      std::copy(pattern->rows.begin(), pattern->rows.end(), SUNSparseMatrix_IndexValues(A_));
      std::fill(SUNSparseMatrix_Data(A_), SUNSparseMatrix_Data(A_) + nonzeros_, 0.0);
      ls_ = SUNLinSol_KLU(yy_, A_, ctx_);
    } else {
      nonzeros_ = n * n;
      A_ = SUNDenseMatrix(n, n, ctx_);
      ls_ = SUNLinSol_Dense(yy_, A_, ctx_);
    }
    if (!A_ || !ls_) throw std::runtime_error("IDA: the linear solver could not be created");
    check(IDAInit(mem_, residual, 0.0, yy_, yp_), "IDAInit");
    check(IDASStolerances(mem_, rtol, atol), "IDASStolerances");
    check(IDASetUserData(mem_, data), "IDASetUserData");
    check(IDASetLinearSolver(mem_, ls_, A_), "IDASetLinearSolver");
    if (jacobian) check(IDASetJacFn(mem_, jacobian), "IDASetJacFn");
    check(IDASetMaxNumSteps(mem_, max_steps), "IDASetMaxNumSteps");
  } catch (...) {
    release();  // a throwing constructor runs no destructor
    throw;
  }
}

IdaSolver::~IdaSolver() { release(); }

void IdaSolver::release() {
  if (mem_) IDAFree(&mem_);
  if (ls_) SUNLinSolFree(ls_);
  if (A_) SUNMatDestroy(A_);
  if (yy_) N_VDestroy(yy_);
  if (yp_) N_VDestroy(yp_);
  if (ctx_) SUNContext_Free(&ctx_);
  ctx_ = nullptr;
  mem_ = nullptr;
  ls_ = nullptr;
  A_ = nullptr;
  yy_ = yp_ = nullptr;
}

void IdaSolver::advance(double t) {
  sunrealtype reached = 0.0;
  check(IDASolve(mem_, t, &reached, yy_, yp_, IDA_NORMAL), "IDASolve");
}

Eigen::Map<const Eigen::VectorXd> IdaSolver::y() const { return {N_VGetArrayPointer(yy_), n_}; }

long IdaSolver::steps() const {
  long s = 0;
  IDAGetNumSteps(mem_, &s);
  return s;
}

long IdaSolver::residual_evaluations() const {
  long s = 0;
  IDAGetNumResEvals(mem_, &s);
  return s;
}

}  // namespace flexgrip::reduction::detail
