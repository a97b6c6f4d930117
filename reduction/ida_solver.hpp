#pragma once
/// @file SUNDIALS IDA (adaptive BDF) owned in one place (internal to reduction/): the context,
/// the state vectors, the Jacobian matrix, the linear solver and the integrator, freed in the
/// right order. The Jacobian is dense (LAPACK-free SUNDIALS dense LU) or sparse, CSC with a
/// fixed pattern, factorised by SuiteSparse KLU (symbolic analysis once, numeric refactorisation
/// per Jacobian).

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace flexgrip::reduction::detail {

enum class IdaLinearSolver { dense, klu };

/// Structurally non-zero entries (row, column) of a sparse Jacobian.
using SparsityPattern = std::vector<std::pair<int, int>>;

/// A fixed compressed-sparse-column structure: column pointers (n + 1) and row indices.
struct CscPattern {
  std::vector<sunindextype> columns, rows;
};

/// The CSC structure of `entries` plus the diagonal, sorted, duplicates removed.
[[nodiscard]] CscPattern csc_pattern(int n, SparsityPattern entries);

/// Writes a Jacobian computed densely into IDA's matrix: all of it (dense), or the entries of
/// `pattern` (KLU; the structure is rewritten too, IDA zeroes it before each call).
void store_jacobian(const Eigen::MatrixXd& dense, SUNMatrix J, const CscPattern& pattern);

class IdaSolver {
 public:
  /// `n` unknowns; residual and (optional; dense only without it) Jacobian receive `data`.
  /// Starts at t = 0 from the consistent (y0, yp0). With IdaLinearSolver::klu, `pattern` is
  /// the Jacobian's structure (csc_pattern; it must outlive the solver). Throws
  /// std::runtime_error naming the call that failed.
  IdaSolver(int n, IDAResFn residual, IDALsJacFn jacobian, void* data, const Eigen::VectorXd& y0, const Eigen::VectorXd& yp0,
            double relative_tolerance, double absolute_tolerance, long max_steps, IdaLinearSolver solver = IdaLinearSolver::dense,
            const CscPattern* pattern = nullptr);
  ~IdaSolver();
  IdaSolver(const IdaSolver&) = delete;
  IdaSolver& operator=(const IdaSolver&) = delete;

  /// Integrates to t (s); the state is then y().
  void advance(double t);
  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> y() const;
  [[nodiscard]] long steps() const;
  [[nodiscard]] long residual_evaluations() const;
  [[nodiscard]] int jacobian_nonzeros() const { return nonzeros_; }

 private:
  void release();
  /// Throws NoConvergence for a negative IDA flag, with IDA's own message (held, never printed).
  void check(int flag, const char* what) const;
  int n_;
  std::string last_error_;  ///< IDA's last error message (its handler writes here instead of stderr)
  int nonzeros_ = 0;
  SUNContext ctx_ = nullptr;
  N_Vector yy_ = nullptr, yp_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
};

}  // namespace flexgrip::reduction::detail
