#pragma once
/// @file SUNDIALS IDA with a dense Jacobian, owned in one place (internal to reduction/): the
/// context, the state vectors, the matrix, the linear solver and the integrator, freed in the
/// right order.

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>

namespace flexgrip::reduction::detail {

class IdaDense {
public:
  /// `n` unknowns; residual and (optional) Jacobian receive `data`. Starts at t = 0 from the
  /// consistent (y0, yp0). Throws std::runtime_error naming the call that failed.
  IdaDense(int n, IDAResFn residual, IDALsJacFn jacobian, void* data, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0,
           double relative_tolerance, double absolute_tolerance, long max_steps);
  ~IdaDense();
  IdaDense(const IdaDense&) = delete;
  IdaDense& operator=(const IdaDense&) = delete;

  /// Integrates to t (s); the state is then y().
  void advance(double t);
  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> y() const;
  [[nodiscard]] long steps() const;
  [[nodiscard]] long residual_evaluations() const;

private:
  void release();
  int n_;
  SUNContext ctx_ = nullptr;
  N_Vector yy_ = nullptr, yp_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
};

}  // namespace flexgrip::reduction::detail
