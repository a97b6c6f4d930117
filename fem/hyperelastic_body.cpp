#include "fem/hyperelastic_body.hpp"
#include "errors/errors.hpp"

#include "fem/element/tet10.hpp"
#include "fem/element/tri6.hpp"

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace flexgrip::fem {

namespace {

/// Reference gradients and weights of the element's quadrature rule.
template <int Dim>
struct Rule;
template <>
struct Rule<2> {
  static void each(const auto& f) {
    for (const auto& q : tri6::quadrature()) f(tri6::shape_gradient(q.xi, q.eta), q.weight);
  }
};
template <>
struct Rule<3> {
  static void each(const auto& f) {
    for (const auto& q : tet10::quadrature()) f(tet10::shape_gradient(q.xi, q.eta, q.zeta), q.weight);
  }
};

double thickness_of(const mesh::TriMesh& m, std::size_t e) { return m.thickness[e]; }
double thickness_of(const mesh::TetMesh&, std::size_t) { return 1.0; }

}  // namespace

template <int Dim>
HyperelasticBody<Dim>::HyperelasticBody(const Mesh& mesh, std::shared_ptr<const MaterialLaw> law, PlaneMode mode)
    : node_count_(mesh.node_count()), elements_(mesh.elements), law_(std::move(law)), mode_(mode) {
  qps_.resize(elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    Eigen::Matrix<double, nodes_per_element, Dim> X;
    for (int a = 0; a < nodes_per_element; ++a) X.row(a) = mesh.nodes.row(elements_[e][static_cast<std::size_t>(a)]);
    std::size_t q = 0;
    Rule<Dim>::each([&](const auto& dN, double w) {
      const Matrix J = X.transpose() * dN;  // ∂X/∂ξ
      const double det = J.determinant();
      if (!(det > 0.0))
        throw flexgrip::InputError("mesh: element " + std::to_string(e) + " is not valid; it is inverted or degenerate (det J <= 0)");
      qps_[e][q].grad = dN * J.inverse();
      qps_[e][q].weight = w * det * thickness_of(mesh, e);
      ++q;
    });
  }
}

template <int Dim>
typename HyperelasticBody<Dim>::Response HyperelasticBody<Dim>::respond_base(const Matrix& F, Order order) const {
  Response r;
  if constexpr (Dim == 2) {
    const PlaneResponse p = evaluate_plane(*law_, mode_, F, order);
    r.energy = p.energy;
    r.P = p.first_piola;
    r.A = p.tangent;
  } else {
    const MaterialResponse m = law_->evaluate(F, order);
    r.energy = m.energy;
    r.P = m.first_piola;
    r.A = m.tangent;
  }
  return r;
}

template <int Dim>
typename HyperelasticBody<Dim>::Response HyperelasticBody<Dim>::respond(const Matrix& F, Order order, std::size_t point) const {
  Response r = respond_base(F, order);
  if (viscous_.empty()) return r;
  const ViscousTerm<Dim>& v = viscous_[point];
  const Matrix E = 0.5 * (F.transpose() * F - Matrix::Identity());
  r.energy = v.scale * r.energy + (v.history.array() * E.array()).sum();
  if (order == Order::energy) return r;
  r.P = v.scale * r.P + F * v.history;  // P = F S
  if (order == Order::stress) return r;
  r.A *= v.scale;  // ∂(F H)_iJ/∂F_kL = δ_ik H_LJ
  for (int i = 0; i < Dim; ++i)
    for (int J = 0; J < Dim; ++J)
      for (int L = 0; L < Dim; ++L) r.A(Dim * i + J, Dim * i + L) += v.history(L, J);
  return r;
}

template <int Dim>
void HyperelasticBody<Dim>::set_viscous_terms(std::vector<ViscousTerm<Dim>> terms) {
  if (!terms.empty() && terms.size() != point_count())
    throw flexgrip::InputError(
        fmt::format("viscous terms: {} is not valid; the body has {} quadrature points", terms.size(), point_count()));
  viscous_ = std::move(terms);
}

template <int Dim>
std::vector<typename HyperelasticBody<Dim>::Stress> HyperelasticBody<Dim>::base_second_piola(const Eigen::VectorXd& u) const {
  std::vector<Stress> out(point_count());
  for_each_qp(u, [&](std::size_t, std::size_t point, const Qp&, const Matrix& F) {
    out[point] = F.inverse() * respond_base(F, Order::stress).P;  // S = F⁻¹ P
  });
  return out;
}

template <int Dim>
template <class Visit>
void HyperelasticBody<Dim>::for_each_qp(const Eigen::VectorXd& u, Visit&& visit) const {
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    Eigen::Matrix<double, nodes_per_element, Dim> ue;
    for (int a = 0; a < nodes_per_element; ++a)
      ue.row(a) = u.template segment<Dim>(Dim * elements_[e][static_cast<std::size_t>(a)]).transpose();
    for (std::size_t p = 0; p < qps_[e].size(); ++p)
      visit(e, e * points_per_element + p, qps_[e][p], Matrix(Matrix::Identity() + ue.transpose() * qps_[e][p].grad));
  }
}

template <int Dim>
double HyperelasticBody<Dim>::energy(const Eigen::VectorXd& u) const {
  double w = 0.0;
  for_each_qp(u, [&](std::size_t, std::size_t point, const Qp& q, const Matrix& F) {
    if (!(F.determinant() > 0.0)) {
      w = std::numeric_limits<double>::infinity();
      return;
    }
    w += respond(F, Order::energy, point).energy * q.weight;
  });
  return w;
}

template <int Dim>
void HyperelasticBody<Dim>::internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f) const {
  f.setZero(dof_count());
  for_each_qp(u, [&](std::size_t e, std::size_t point, const Qp& q, const Matrix& F) {
    const Matrix P = respond(F, Order::stress, point).P;
    const Eigen::Matrix<double, nodes_per_element, Dim> fe = q.grad * P.transpose() * q.weight;  // f_a,i = P_iJ ∂N_a/∂X_J
    for (int a = 0; a < nodes_per_element; ++a)
      f.template segment<Dim>(Dim * elements_[e][static_cast<std::size_t>(a)]) += fe.row(a).transpose();
  });
}

template <int Dim>
double HyperelasticBody<Dim>::energy_and_internal_force(const Eigen::VectorXd& u, Eigen::VectorXd& f) const {
  f.setZero(dof_count());
  double w = 0.0;
  for_each_qp(u, [&](std::size_t e, std::size_t point, const Qp& q, const Matrix& F) {
    if (!(F.determinant() > 0.0)) {
      w = std::numeric_limits<double>::infinity();
      return;
    }
    const Response r = respond(F, Order::stress, point);
    w += r.energy * q.weight;
    const Eigen::Matrix<double, nodes_per_element, Dim> fe = q.grad * r.P.transpose() * q.weight;
    for (int a = 0; a < nodes_per_element; ++a)
      f.template segment<Dim>(Dim * elements_[e][static_cast<std::size_t>(a)]) += fe.row(a).transpose();
  });
  return w;
}

template <int Dim>
void HyperelasticBody<Dim>::element_matrix(std::size_t e, const Eigen::VectorXd& u, ElementMatrix& ke, ElementVector& fe) const {
  Eigen::Matrix<double, nodes_per_element, Dim> ue;
  for (int a = 0; a < nodes_per_element; ++a)
    ue.row(a) = u.template segment<Dim>(Dim * elements_[e][static_cast<std::size_t>(a)]).transpose();
  ke.setZero();
  fe.setZero();
  for (std::size_t p = 0; p < qps_[e].size(); ++p) {
    const Qp& q = qps_[e][p];
    const Matrix F = Matrix::Identity() + ue.transpose() * q.grad;
    const Response r = respond(F, Order::tangent, e * points_per_element + p);
    // f_a,i = P_iJ ∂N_a/∂X_J;  K_(a i)(b k) = ∂N_a/∂X_J A_iJkL ∂N_b/∂X_L, one Dim×Dim block
    // A_ik = A(Dim·i + ·, Dim·k + ·) at a time (the B-matrix form multiplies mostly zeros)
    const Eigen::Matrix<double, nodes_per_element, Dim> fa = q.grad * r.P.transpose() * q.weight;
    for (int a = 0; a < nodes_per_element; ++a) fe.template segment<Dim>(Dim * a) += fa.row(a).transpose();
    // A is symmetric (A_ik = A_kiᵀ), so K_ki = K_ikᵀ: the blocks k ≥ i, the others mirrored
    // below. Coefficient-based products: at these fixed sizes Eigen's GEMM path costs more in
    // packing than the multiplications (3-D: 10×3·3×10).
    for (int i = 0; i < Dim; ++i)
      for (int k = i; k < Dim; ++k) {
        const Eigen::Matrix<double, nodes_per_element, Dim> GA =
            q.grad.lazyProduct(r.A.template block<Dim, Dim>(Dim * i, Dim * k) * q.weight);
        const Eigen::Matrix<double, nodes_per_element, nodes_per_element> Kik = GA.lazyProduct(q.grad.transpose());
        for (int b = 0; b < nodes_per_element; ++b)
          for (int a = 0; a < nodes_per_element; ++a) ke(Dim * a + i, Dim * b + k) += Kik(a, b);
      }
  }
  for (int i = 0; i < Dim; ++i)
    for (int k = 0; k < i; ++k)
      for (int b = 0; b < nodes_per_element; ++b)
        for (int a = 0; a < nodes_per_element; ++a) ke(Dim * a + i, Dim * b + k) = ke(Dim * b + k, Dim * a + i);
}

template <int Dim>
std::vector<ElementState> HyperelasticBody<Dim>::element_states(const Eigen::VectorXd& u) const {
  std::vector<ElementState> out(elements_.size());
  for_each_qp(u, [&](std::size_t e, std::size_t, const Qp&, const Matrix& F) {
    Eigen::Matrix3d F3, P3 = Eigen::Matrix3d::Zero();
    if constexpr (Dim == 2) {
      const PlaneResponse r = evaluate_plane(*law_, mode_, F, Order::stress);
      F3 = embed(F, r.stretch_33);
      P3.topLeftCorner<2, 2>() = r.first_piola;
      if (mode_ == PlaneMode::plane_strain) P3(2, 2) = law_->evaluate(F3, Order::stress).first_piola(2, 2);
    } else {
      F3 = F;
      P3 = law_->evaluate(F3, Order::stress).first_piola;
    }
    double largest = 0.0;  // eigenvalue of C = FᵀF
    if constexpr (Dim == 2) {
      // C is block diagonal: the in-plane 2×2 block's larger eigenvalue, or F₃₃²
      const Eigen::Matrix2d C = F.transpose() * F;
      const double mean = 0.5 * (C(0, 0) + C(1, 1)), half = 0.5 * (C(0, 0) - C(1, 1));
      largest = std::max(mean + std::sqrt(half * half + C(0, 1) * C(0, 1)), F3(2, 2) * F3(2, 2));
    } else {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> c(F3.transpose() * F3, Eigen::EigenvaluesOnly);
      largest = c.eigenvalues().maxCoeff();
    }
    const double strain = std::sqrt(largest) - 1.0;
    const Eigen::Matrix3d s = P3 * F3.transpose() / F3.determinant();  // Cauchy
    const Eigen::Matrix3d dev = s - s.trace() / 3.0 * Eigen::Matrix3d::Identity();
    const double vm = std::sqrt(1.5 * (dev.array() * dev.array()).sum());
    out[e].max_principal_strain = std::max(out[e].max_principal_strain, strain);
    out[e].von_mises = std::max(out[e].von_mises, vm);
  });
  return out;
}

template class HyperelasticBody<2>;
template class HyperelasticBody<3>;

}  // namespace flexgrip::fem
