#include "fem/plane_hyperelastic.hpp"

#include "fem/element/tri6.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flexgrip::fem {

PlaneHyperelastic::PlaneHyperelastic(const mesh::TriMesh& mesh, std::shared_ptr<const MaterialLaw> law,
                                     PlaneMode mode)
    : node_count_(mesh.node_count()), elements_(mesh.elements), law_(std::move(law)), mode_(mode) {
  qps_.resize(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    Eigen::Matrix<double, 6, 2> X;
    for (int a = 0; a < 6; ++a) X.row(a) = mesh.nodes.row(elements_[e][static_cast<std::size_t>(a)]);
    const auto& rule = tri6::quadrature();
    for (std::size_t q = 0; q < rule.size(); ++q) {
      const auto dN = tri6::shape_gradient(rule[q].xi, rule[q].eta);
      const Eigen::Matrix2d J = X.transpose() * dN;  // ∂X/∂ξ
      const double det = J.determinant();
      if (!(det > 0.0))
        throw std::invalid_argument("mesh: element " + std::to_string(e) +
                                    " is not valid; it is inverted or degenerate (det J <= 0)");
      qps_[e][q].grad = dN * J.inverse();
      qps_[e][q].weight = rule[q].weight * det * mesh.thickness[e];
    }
  }
}

template <class Visit>
void PlaneHyperelastic::for_each_qp(const Eigen::VectorXd& u, Visit&& visit) const {
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    Eigen::Matrix<double, 6, 2> ue;
    for (int a = 0; a < 6; ++a) ue.row(a) = u.segment<2>(2 * elements_[e][static_cast<std::size_t>(a)]).transpose();
    for (const Qp& q : qps_[e]) {
      const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + ue.transpose() * q.grad;
      visit(e, q, F);
    }
  }
}

double PlaneHyperelastic::energy(const Eigen::VectorXd& u) const {
  double w = 0.0;
  for_each_qp(u, [&](std::size_t, const Qp& q, const Eigen::Matrix2d& F) {
    if (!(F.determinant() > 0.0)) {
      w = std::numeric_limits<double>::infinity();
      return;
    }
    w += evaluate_plane(*law_, mode_, F, Order::energy).energy * q.weight;
  });
  return w;
}

void PlaneHyperelastic::internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f) const {
  f.setZero(dof_count());
  for_each_qp(u, [&](std::size_t e, const Qp& q, const Eigen::Matrix2d& F) {
    const Eigen::Matrix2d P = evaluate_plane(*law_, mode_, F, Order::stress).first_piola;
    const Eigen::Matrix<double, 6, 2> fe = q.grad * P.transpose() * q.weight;  // f_a,i = P_iJ ∂N_a/∂X_J
    for (int a = 0; a < 6; ++a) f.segment<2>(2 * elements_[e][static_cast<std::size_t>(a)]) += fe.row(a).transpose();
  });
}

void PlaneHyperelastic::element_matrix(std::size_t e, const Eigen::VectorXd& u, ElementMatrix& ke,
                                       ElementVector& fe) const {
  Eigen::Matrix<double, 6, 2> ue;
  for (int a = 0; a < 6; ++a) ue.row(a) = u.segment<2>(2 * elements_[e][static_cast<std::size_t>(a)]).transpose();
  ke.setZero();
  fe.setZero();
  for (const Qp& q : qps_[e]) {
    const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + ue.transpose() * q.grad;
    const PlaneResponse r = evaluate_plane(*law_, mode_, F);
    // B(2i+J, 2a+k) = ∂F_iJ/∂u_ak = δ_ik ∂N_a/∂X_J;  f = Bᵀ P,  K = Bᵀ A B
    Eigen::Matrix<double, 4, 12> B = Eigen::Matrix<double, 4, 12>::Zero();
    for (int a = 0; a < 6; ++a)
      for (int J = 0; J < 2; ++J) {
        B(J, 2 * a) = q.grad(a, J);
        B(2 + J, 2 * a + 1) = q.grad(a, J);
      }
    Eigen::Vector4d P;
    P << r.first_piola(0, 0), r.first_piola(0, 1), r.first_piola(1, 0), r.first_piola(1, 1);
    fe.noalias() += B.transpose() * (P * q.weight);
    ke.noalias() += B.transpose() * (r.tangent * q.weight) * B;
  }
}

std::vector<ElementState> PlaneHyperelastic::element_states(const Eigen::VectorXd& u) const {
  std::vector<ElementState> out(elements_.size());
  for_each_qp(u, [&](std::size_t e, const Qp&, const Eigen::Matrix2d& F) {
    const PlaneResponse r = evaluate_plane(*law_, mode_, F);
    const Eigen::Matrix3d F3 = embed(F, r.stretch_33);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> c(F3.transpose() * F3, Eigen::EigenvaluesOnly);
    const double strain = std::sqrt(c.eigenvalues().maxCoeff()) - 1.0;
    Eigen::Matrix3d P3 = Eigen::Matrix3d::Zero();
    P3.topLeftCorner<2, 2>() = r.first_piola;
    if (mode_ == PlaneMode::plane_strain) P3(2, 2) = law_->evaluate(F3).first_piola(2, 2);
    const Eigen::Matrix3d s = P3 * F3.transpose() / F3.determinant();  // Cauchy
    const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
    const double vm = std::sqrt(1.5 * (dev.array() * dev.array()).sum());
    out[e].max_principal_strain = std::max(out[e].max_principal_strain, strain);
    out[e].von_mises = std::max(out[e].von_mises, vm);
  });
  return out;
}

}  // namespace flexgrip::fem
