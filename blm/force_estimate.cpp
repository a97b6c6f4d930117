#include "blm/force_estimate.hpp"

#include <Eigen/Eigenvalues>

namespace flexgrip::blm {

ForceEstimate estimate_forces(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, const InputVector& u) {
  const double dfa = u(model.actuator) - model.actuator_bar();
  const ForceJacobian J = model.force_jacobian(dfa);
  ForceEstimate e;
  e.mean = model.contact_forces(x_hat, u);
  e.cov = J * P * J.transpose();
  e.cov = 0.5 * (e.cov + e.cov.transpose()).eval();
  return e;
}

ForceVector sorted_eigenvalues(const ForceMatrix& cov) {
  const Eigen::SelfAdjointEigenSolver<ForceMatrix> eig(cov, Eigen::EigenvaluesOnly);
  // ascending from Eigen; reverse for the thesis's descending order
  return eig.eigenvalues().reverse();
}

}  // namespace flexgrip::blm
