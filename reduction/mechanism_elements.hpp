#pragma once
/// @file Energies and outputs of the PRBM's elements, templated on the scalar so that nested
/// forward-mode automatic differentiation gives their derivatives (internal to reduction/).

#include "reduction/planar_mechanism.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <array>
#include <cmath>

namespace flexgrip::reduction::detail {

inline double value_of(double x) { return x; }
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& x) {
  return value_of(x.value());
}

/// A constant of scalar type T (nested AutoDiffScalars do not mix with double in arithmetic).
template <class T>
struct Lift {
  static T from(double c) { return T(c); }
};
template <class D>
struct Lift<Eigen::AutoDiffScalar<D>> {
  using A = Eigen::AutoDiffScalar<D>;
  static A from(double c) { return A(Lift<typename A::Real>::from(c)); }
};
template <class T>
T k(double c) {
  return Lift<T>::from(c);
}

template <class T>
using V2 = Eigen::Matrix<T, 2, 1>;

template <class T>
T dot2(const V2<T>& a, const V2<T>& b) {
  return a(0) * b(0) + a(1) * b(1);
}

template <class T>
V2<T> lift(const Eigen::Vector2d& v) {
  return V2<T>(k<T>(v.x()), k<T>(v.y()));
}

/// World position of reference point p of a body with origin o displaced by (ux, uy, φ).
template <class T>
V2<T> place(const T& ux, const T& uy, const T& phi, const Eigen::Vector2d& o, const Eigen::Vector2d& p) {
  using std::cos;
  using std::sin;
  const T c = cos(phi), s = sin(phi);
  const Eigen::Vector2d r = p - o;
  const T rx = k<T>(r.x()), ry = k<T>(r.y());
  return V2<T>(k<T>(o.x()) + ux + c * rx - s * ry, k<T>(o.y()) + uy + s * rx + c * ry);
}

template <class T>
V2<T> rotate(const T& phi, const Eigen::Vector2d& v) {
  using std::cos;
  using std::sin;
  const T c = cos(phi), s = sin(phi);
  const T vx = k<T>(v.x()), vy = k<T>(v.y());
  return V2<T>(c * vx - s * vy, s * vx + c * vy);
}

/// A hinge's pose w = (d_x, d_y, t) in the variables v = (q_a, q_b) of its two bodies: the
/// relative displacement d of its point (hinge frame of body a), the deflection t = φ_b − φ_a −
/// neutral, and their derivatives J = ∂w/∂v (3×6) in closed form. For an energy F(w) with
/// gradient F_w, the Hessian over v is Jᵀ F_ww J + add_curvature(F_w).
struct HingePose {
  Eigen::Vector3d w;
  Eigen::Matrix<double, 3, 6> J;
  Eigen::Matrix<double, 2, 6> D;  // ∂Δ/∂v, Δ = p_b − p_a
  Eigen::Vector2d ra, rb, delta, ex, ey;
  static HingePose at(const Hinge& h, const Eigen::Vector2d& oa, const Eigen::Vector2d& ob, const Eigen::Matrix<double, 6, 1>& v);
  /// Adds F_w's part of the Hessian, F_dx ∂²d_x/∂v² + F_dy ∂²d_y/∂v² (t is linear in v).
  void add_curvature(const Eigen::Vector3d& Fw, Eigen::Matrix<double, 6, 6>& H) const;
};

/// Hinge: variables (q_a, q_b). Energy U(θ) + ½ eᵀ K_t(θ) e, e = d − d0(θ) (reduction/hinge_model.hpp):
/// its load dependence is the path's, by reciprocity. Without load dependence the path keeps only
/// its part across the bisector and K_t its value at 0°, so that no axial force changes the moment.
struct HingeEnergy {
  static constexpr int N = 6;
  const Hinge* h;
  Eigen::Vector2d oa, ob;
  bool load_dependence;

  /// K_t(θ)·e (written out: Eigen's products need Scalar(0), which nested AutoDiffScalars lack).
  template <class T>
  V2<T> support_times(const T& t, const V2<T>& e) const {
    const HingeModel& m = h->model;
    if (!load_dependence || !m.varying_support())
      return V2<T>(k<T>(m.support(0, 0)) * e(0) + k<T>(m.support(0, 1)) * e(1),
                   k<T>(m.support(1, 0)) * e(0) + k<T>(m.support(1, 1)) * e(1));
    const auto c = m.compliance_at(t, value_of(t), [](double x) { return k<T>(x); });
    const T det = c[0] * c[2] - c[1] * c[1];
    return V2<T>((c[2] * e(0) - c[1] * e(1)) / det, (c[0] * e(1) - c[1] * e(0)) / det);
  }

  /// e = d − offset − d0(θ), the path's y part only with load dependence.
  template <class T>
  V2<T> path_error(const V2<T>& d, const T& t) const {
    const HingeModel& m = h->model;
    const V2<T> path = (lift<T>(m.a1) + (lift<T>(m.a2) + (lift<T>(m.a3) + lift<T>(m.a4) * t) * t) * t) * t;
    const V2<T> e = d - lift<T>(h->neutral_offset);
    return V2<T>(e(0) - path(0), load_dependence ? T(e(1) - path(1)) : T(e(1)));
  }

  /// Relative displacement in the hinge frame, deflection angle, and the path error e.
  template <class T>
  void kinematics(const Eigen::Matrix<T, N, 1>& v, V2<T>& d, T& t, V2<T>& e) const {
    using std::cos;
    using std::sin;
    const V2<T> pa = place(v(0), v(1), v(2), oa, h->point);
    const V2<T> pb = place(v(3), v(4), v(5), ob, h->point);
    const T beta = k<T>(h->bisector) + v(2);
    const V2<T> ey(cos(beta), sin(beta));
    const V2<T> ex(sin(beta), -cos(beta));
    const V2<T> delta = pb - pa;
    d = V2<T>(dot2<T>(ex, delta), dot2<T>(ey, delta));
    t = v(5) - v(2) - k<T>(h->neutral);
    e = path_error(d, t);
  }

  /// The energy as a function of the relative displacement d (hinge frame) and the deflection t.
  template <class T>
  T energy_of(const V2<T>& d, const T& t) const {
    const HingeModel& m = h->model;
    const V2<T> e = path_error(d, t);
    return k<T>(0.5) * dot2<T>(e, support_times(t, e)) + t * t * (k<T>(0.5 * m.k0) + t * (k<T>(m.m2 / 3.0) + t * k<T>(m.m3 / 4.0)));
  }

  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    V2<T> d, e;
    T t;
    kinematics(v, d, t, e);
    return energy_of(d, t);
  }

  /// Value, gradient and Hessian over the six variables: the energy's in (d_x, d_y, t) by
  /// automatic differentiation in three variables, the kinematics' in closed form (a rigid
  /// rotation's derivatives), chained. The same as nested differentiation in six variables to
  /// round-off (tests/reduction/test_prbm.cpp), a fifth of its cost.
  /// Without H, the gradient alone (the energy's in three variables to first order).
  void derivatives(const Eigen::Matrix<double, N, 1>& v, double& value, Eigen::Matrix<double, N, 1>& g,
                   Eigen::Matrix<double, N, N>* H) const;

  /// The rotational spring's moment M_e = U'(t) (N·m): what a viscoelastic hinge relaxes (the
  /// path's coupling to the force is geometry, not the material's).
  template <class T>
  T rotational_moment(const Eigen::Matrix<T, N, 1>& v) const {
    V2<T> d, e;
    T t;
    kinematics(v, d, t, e);
    const HingeModel& m = h->model;
    return t * (k<T>(m.k0) + t * (k<T>(m.m2) + t * k<T>(m.m3)));
  }

  /// The force the hinge transmits, K_t(θ) e (hinge frame: x across, y along the bisector), N.
  template <class T>
  V2<T> transmitted(const Eigen::Matrix<T, N, 1>& v) const {
    V2<T> d, e;
    T t;
    kinematics(v, d, t, e);
    return support_times(t, e);
  }

  /// Force on body b at the hinge, world, N.
  template <class T>
  V2<T> force_on_b(const Eigen::Matrix<T, N, 1>& v) const {
    using std::cos;
    using std::sin;
    const V2<T> dE = transmitted(v);
    const T beta = k<T>(h->bisector) + v(2);
    const V2<T> ey(cos(beta), sin(beta));
    const V2<T> ex(sin(beta), -cos(beta));
    return -(ex * dE(0) + ey * dE(1));
  }
};

/// Guide: variables (q_a, q_b).
struct GuideEnergy {
  static constexpr int N = 6;
  const Guide* g;
  Eigen::Vector2d oa, ob;
  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    const V2<T> delta = place(v(3), v(4), v(5), ob, g->point) - place(v(0), v(1), v(2), oa, g->point);
    const V2<T> along = rotate(v(2), g->direction);
    const V2<T> across(-along(1), along(0));
    const T s = dot2<T>(along, delta) - k<T>(g->rest), c = dot2<T>(across, delta), r = v(5) - v(2);
    return k<T>(0.5 * g->stiffness_along) * s * s + k<T>(0.5 * g->stiffness_across) * c * c + k<T>(0.5 * g->stiffness_rotation) * r * r;
  }
};

/// Contact: variables (q_body, q_object, x_o, y_o, x_i, y_i); x_o, y_o are constant zeros when
/// the object has no reference point.
struct ContactEnergy {
  static constexpr int N = 10;
  const Contact* c;
  Eigen::Vector2d ob;
  const Eigen::Vector2d* pivot = nullptr;  ///< the object's origin when x has no reference point
  template <class T>
  T penetration(const Eigen::Matrix<T, N, 1>& v) const {
    const V2<T> ps = place(v(0), v(1), v(2), ob, c->point);
    const V2<T> n = rotate(v(2), c->normal);
    using std::cos;
    using std::sin;
    return k<T>(c->radius) - dot2<T>(n, V2<T>(centre(v) - ps));
  }
  /// The circle's centre: (x_o, y_o) + w + R(ψ)(x_i, y_i); without a reference point (pivot set)
  /// x_i is the centre itself and the object turns about its body's origin p:
  /// p + w + R(ψ)(x_i − p).
  template <class T>
  V2<T> centre(const Eigen::Matrix<T, N, 1>& v) const {
    using std::cos;
    using std::sin;
    const T cs = cos(v(5)), sn = sin(v(5));
    if (!pivot) return V2<T>(v(6) + v(3) + cs * v(8) - sn * v(9), v(7) + v(4) + sn * v(8) + cs * v(9));
    const T a = v(8) - k<T>(pivot->x()), b = v(9) - k<T>(pivot->y());
    return V2<T>(k<T>(pivot->x()) + v(3) + cs * a - sn * b, k<T>(pivot->y()) + v(4) + sn * a + cs * b);
  }
  /// Tangential coordinate of the circle centre along the surface (body frame), m.
  template <class T>
  T tangential(const Eigen::Matrix<T, N, 1>& v) const {
    const V2<T> ps = place(v(0), v(1), v(2), ob, c->point);
    const Eigen::Vector2d tangent(c->normal.y(), -c->normal.x());
    const V2<T> t = rotate(v(2), tangent);
    return dot2<T>(t, V2<T>(centre(v) - ps));
  }

  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    const T p = penetration(v);
    if (value_of(p) <= 0.0) return k<T>(0.0);
    return k<T>(0.5 * c->stiffness) * p * p;
  }
  template <class T>
  T force(const Eigen::Matrix<T, N, 1>& v) const {
    const T p = penetration(v);
    if (value_of(p) <= 0.0) return k<T>(0.0);
    return k<T>(c->stiffness) * p;
  }
};

/// Object support: variables q_object.
struct SupportEnergy {
  static constexpr int N = 3;
  double stiffness, rotation;
  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    return k<T>(0.5 * stiffness) * (v(0) * v(0) + v(1) * v(1)) + k<T>(0.5 * rotation) * v(2) * v(2);
  }
};

/// Loads: variables (q_slider, q_object, f_e,x, f_e,y, f_a).
struct LoadEnergy {
  static constexpr int N = 9;
  Eigen::Vector2d actuation;
  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    return -v(8) * (k<T>(actuation.x()) * v(0) + k<T>(actuation.y()) * v(1)) + v(6) * v(3) + v(7) * v(4);
  }
};

/// A further actuator: variables (q_body, f_a,k); potential −f_a,k d·u.
struct ActuatorEnergy {
  static constexpr int N = 4;
  Eigen::Vector2d direction;
  template <class T>
  T operator()(const Eigen::Matrix<T, N, 1>& v) const {
    return -v(3) * (k<T>(direction.x()) * v(0) + k<T>(direction.y()) * v(1));
  }
};

// ---- derivatives -------------------------------------------------------------------------

template <int N>
using Ad1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
template <int N>
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1<N>, N, 1>>;

/// Value, gradient and Hessian of f at x.
template <int N, class F>
void second_order(const F& f, const Eigen::Matrix<double, N, 1>& x, double& value, Eigen::Matrix<double, N, 1>& g,
                  Eigen::Matrix<double, N, N>& H) {
  Eigen::Matrix<Ad2<N>, N, 1> v;
  for (int i = 0; i < N; ++i) {
    v(i).value() = Ad1<N>(x(i), Eigen::Matrix<double, N, 1>::Unit(i));
    v(i).derivatives().setConstant(Ad1<N>(0.0));
    v(i).derivatives()(i) = Ad1<N>(1.0);
  }
  const Ad2<N> r = f(v);
  value = r.value().value();
  g = r.value().derivatives();
  for (int i = 0; i < N; ++i) {
    const Ad1<N>& di = r.derivatives()(i);
    H.row(i) = di.derivatives().transpose();
  }
}

inline HingePose HingePose::at(const Hinge& h, const Eigen::Vector2d& oa, const Eigen::Vector2d& ob, const Eigen::Matrix<double, 6, 1>& v) {
  HingePose p;
  // Δ = p_b − p_a with p = o + u + R(φ)(P − o); its first derivatives D (2×6) and the two
  // second ones, ∂²Δ/∂φ_a² = R(φ_a)(P − o_a) and ∂²Δ/∂φ_b² = −R(φ_b)(P − o_b)
  const Eigen::Vector2d pa = h.point - oa, pb = h.point - ob;
  const double ca = std::cos(v(2)), sa = std::sin(v(2)), cb = std::cos(v(5)), sb = std::sin(v(5));
  p.ra = Eigen::Vector2d(ca * pa.x() - sa * pa.y(), sa * pa.x() + ca * pa.y());
  p.rb = Eigen::Vector2d(cb * pb.x() - sb * pb.y(), sb * pb.x() + cb * pb.y());
  p.delta =
      Eigen::Vector2d((ob.x() + v(3) + p.rb.x()) - (oa.x() + v(0) + p.ra.x()), (ob.y() + v(4) + p.rb.y()) - (oa.y() + v(1) + p.ra.y()));
  p.D << -1.0, 0.0, p.ra.y(), 1.0, 0.0, -p.rb.y(),  //
      0.0, -1.0, -p.ra.x(), 0.0, 1.0, p.rb.x();
  const double beta = h.bisector + v(2);
  p.ey = Eigen::Vector2d(std::cos(beta), std::sin(beta));
  p.ex = Eigen::Vector2d(std::sin(beta), -std::cos(beta));
  // w = (d_x, d_y, t): d_x = e_x·Δ, d_y = e_y·Δ with ∂e_x/∂φ_a = e_y, ∂e_y/∂φ_a = −e_x
  p.J.row(0) = p.ex.transpose() * p.D;
  p.J.row(1) = p.ey.transpose() * p.D;
  p.J(0, 2) += p.ey.dot(p.delta);
  p.J(1, 2) -= p.ex.dot(p.delta);
  p.J.row(2) << 0.0, 0.0, -1.0, 0.0, 0.0, 1.0;
  p.w = Eigen::Vector3d(p.ex.dot(p.delta), p.ey.dot(p.delta), v(5) - v(2) - h.neutral);
  return p;
}

inline void HingePose::add_curvature(const Eigen::Vector3d& Fw, Eigen::Matrix<double, 6, 6>& H) const {
  // F_dx ∂²d_x + F_dy ∂²d_y: the rotations' terms, rows and columns 2 and 5 only
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector2d Di = D.col(i);
    const double sx = ey.dot(Di), sy = -ex.dot(Di);  // ∂(∂d/∂v_i)/∂φ_a through e_x, e_y
    const double add = Fw(0) * sx + Fw(1) * sy;
    H(2, i) += add;
    H(i, 2) += add;
  }
  H(2, 2) += Fw(0) * (ex.dot(ra) - ex.dot(delta)) + Fw(1) * (ey.dot(ra) - ey.dot(delta));
  H(5, 5) += -(Fw(0) * ex.dot(rb) + Fw(1) * ey.dot(rb));
}

inline void HingeEnergy::derivatives(const Eigen::Matrix<double, N, 1>& v, double& value, Eigen::Matrix<double, N, 1>& g,
                                     Eigen::Matrix<double, N, N>* Hp) const {
  const HingePose p = HingePose::at(*h, oa, ob, v);
  const Eigen::Matrix<double, 3, 1>& w = p.w;
  const auto energy = [this](const auto& x) { return energy_of(V2<typename std::remove_cvref_t<decltype(x)>::Scalar>(x(0), x(1)), x(2)); };
  Eigen::Matrix<double, 3, 1> Fw;
  if (!Hp) {
    using A = Ad1<3>;
    const Eigen::Matrix<A, 3, 1> x(A(w(0), Eigen::Vector3d::Unit(0)), A(w(1), Eigen::Vector3d::Unit(1)), A(w(2), Eigen::Vector3d::Unit(2)));
    const A r = energy(x);
    value = r.value();
    g = p.J.transpose() * r.derivatives();
    return;
  }
  Eigen::Matrix<double, 3, 3> Fww;
  second_order<3>(energy, w, value, Fw, Fww);
  g = p.J.transpose() * Fw;
  Eigen::Matrix<double, N, N>& H = *Hp;
  H = p.J.transpose() * Fww * p.J;
  p.add_curvature(Fw, H);
}

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
template <int N>
using Ad1d = Eigen::AutoDiffScalar<Eigen::Matrix<Dual, N, 1>>;
template <int N>
using Ad2d = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1d<N>, N, 1>>;

/// d/dε of the Hessian of f at x + ε·dir.
template <int N, class F>
Eigen::Matrix<double, N, N> hessian_rate(const F& f, const Eigen::Matrix<double, N, 1>& x, const Eigen::Matrix<double, N, 1>& dir) {
  Eigen::Matrix<Ad2d<N>, N, 1> v;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, 1, 1> dd;
    dd(0) = dir(i);
    const Dual xi(x(i), dd);
    Eigen::Matrix<Dual, N, 1> unit;
    for (int j = 0; j < N; ++j) unit(j) = Dual(j == i ? 1.0 : 0.0);
    v(i).value() = Ad1d<N>(xi, unit);
    for (int j = 0; j < N; ++j) {
      Eigen::Matrix<Dual, N, 1> zero;
      for (int k = 0; k < N; ++k) zero(k) = Dual(0.0);
      v(i).derivatives()(j) = Ad1d<N>(Dual(j == i ? 1.0 : 0.0), zero);
    }
  }
  const Ad2d<N> r = f(v);
  Eigen::Matrix<double, N, N> dH;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) dH(i, j) = r.derivatives()(i).derivatives()(j).derivatives()(0);
  return dH;
}

}  // namespace flexgrip::reduction::detail
