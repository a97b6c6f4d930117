#include "reduction/ida_dense.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace flexgrip::reduction::detail {

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("IDA: ") + what + " failed (flag " + std::to_string(flag) + ")");
}
}  // namespace

IdaDense::IdaDense(int n, IDAResFn residual, IDALsJacFn jacobian, void* data, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0,
                   double rtol, double atol, long max_steps)
    : n_(n) {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("IDA: SUNContext_Create failed");
  yy_ = N_VNew_Serial(n, ctx_);
  yp_ = N_VNew_Serial(n, ctx_);
  std::copy(y0.data(), y0.data() + n, N_VGetArrayPointer(yy_));
  std::copy(yp0.data(), yp0.data() + n, N_VGetArrayPointer(yp_));
  A_ = SUNDenseMatrix(n, n, ctx_);
  ls_ = SUNLinSol_Dense(yy_, A_, ctx_);
  mem_ = IDACreate(ctx_);
  try {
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

IdaDense::~IdaDense() { release(); }

void IdaDense::release() {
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

void IdaDense::advance(double t) {
  sunrealtype reached = 0.0;
  check(IDASolve(mem_, t, &reached, yy_, yp_, IDA_NORMAL), "IDASolve");
}

Eigen::Map<const Eigen::VectorXd> IdaDense::y() const { return {N_VGetArrayPointer(yy_), n_}; }

long IdaDense::steps() const {
  long s = 0;
  IDAGetNumSteps(mem_, &s);
  return s;
}

long IdaDense::residual_evaluations() const {
  long s = 0;
  IDAGetNumResEvals(mem_, &s);
  return s;
}

}  // namespace flexgrip::reduction::detail
