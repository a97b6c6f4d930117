#include "reduction/planar_mechanism.hpp"
#include "errors/errors.hpp"

#include "blm/input_error.hpp"
#include "reduction/mechanism_elements.hpp"
#include "reduction/model_limits.hpp"

#include <fmt/format.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace flexgrip::reduction {

using detail::ActuatorEnergy;
using detail::ContactEnergy;
using detail::GuideEnergy;
using detail::HingeEnergy;
using detail::LoadEnergy;
using detail::SupportEnergy;

namespace {

/// Parameters after q in the variable vector: x (n_x) then u (n_u).
int parameter_count(const Mechanism& m) { return m.param_count() + m.input_count(); }

/// Index of body b's first unknown in q, −1 for the ground.
int dof(int body) { return body == 0 ? -1 : 3 * (body - 1); }

/// Variable indices: q first (nq), then x (n_x), then u (n_u); −1 for a constant zero.
template <std::size_t N>
using Index = std::array<int, N>;

void put_body(int body, int* out) {
  const int d = dof(body);
  for (int k = 0; k < 3; ++k) out[k] = d < 0 ? -1 : d + k;
}

/// The variables of an element between bodies a and b (hinges, guides).
Index<6> pair_variables(int a, int b) {
  Index<6> idx;
  put_body(a, &idx[0]);
  put_body(b, &idx[3]);
  return idx;
}

/// A contact's variables: its body, the object, (x_o, y_o) and its circle's (x_i, y_i).
Index<10> contact_variables(const Mechanism& m, const Contact& c) {
  const int nq = m.unknowns();
  Index<10> idx;
  put_body(c.body, &idx[0]);
  put_body(m.object, &idx[3]);
  const int first = m.reference_point ? 2 : 0;
  idx[6] = m.reference_point ? nq : -1;
  idx[7] = m.reference_point ? nq + 1 : -1;
  idx[8] = nq + first + 2 * c.circle;
  idx[9] = nq + first + 1 + 2 * c.circle;
  return idx;
}

ContactEnergy contact_energy(const Mechanism& m, const Contact& c) {
  return {&c, m.bodies[static_cast<std::size_t>(c.body)].origin,
          m.reference_point ? nullptr : &m.bodies[static_cast<std::size_t>(m.object)].origin};
}

/// Calls visit(functor, indices) for every energy element.
template <class Visit>
void for_each_energy(const Mechanism& m, Visit&& visit) {
  const int nq = m.unknowns();
  for (const auto& h : m.hinges) {
    const Index<6> idx = pair_variables(h.body_a, h.body_b);
    visit(HingeEnergy{&h, m.bodies[static_cast<std::size_t>(h.body_a)].origin, m.bodies[static_cast<std::size_t>(h.body_b)].origin,
                      m.load_dependence},
          idx);
  }
  for (const auto& g : m.guides) {
    const Index<6> idx = pair_variables(g.body_a, g.body_b);
    visit(GuideEnergy{&g, m.bodies[static_cast<std::size_t>(g.body_a)].origin, m.bodies[static_cast<std::size_t>(g.body_b)].origin}, idx);
  }
  for (const auto& c : m.contacts) {
    const Index<10> idx = contact_variables(m, c);
    visit(contact_energy(m, c), idx);
  }
  {
    Index<3> idx;
    put_body(m.object, &idx[0]);
    visit(SupportEnergy{m.object_support, m.object_rotation_support}, idx);
  }
  {
    Index<9> idx;
    put_body(m.slider, &idx[0]);
    put_body(m.object, &idx[3]);
    for (int k = 0; k < 3; ++k) idx[static_cast<std::size_t>(6 + k)] = nq + m.param_count() + k;
    visit(LoadEnergy{m.actuation}, idx);
  }
  for (std::size_t a = 0; a < m.more_actuators.size(); ++a) {
    Index<4> idx;
    put_body(m.more_actuators[a].body, &idx[0]);
    idx[3] = nq + m.param_count() + 3 + static_cast<int>(a);
    visit(ActuatorEnergy{m.more_actuators[a].direction}, idx);
  }
}

template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> gather(const Eigen::VectorXd& v, const Index<N>& idx) {
  Eigen::Matrix<double, static_cast<int>(N), 1> x;
  for (std::size_t i = 0; i < N; ++i) x(static_cast<Eigen::Index>(i)) = idx[i] < 0 ? 0.0 : v(idx[i]);
  return x;
}

Eigen::VectorXd variables(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u) {
  Eigen::VectorXd v(m.unknowns() + parameter_count(m));
  v << q, x, u;
  return v;
}

/// Energy, gradient and Hessian over all variables (q and parameters).
struct Assembly {
  double energy = 0.0;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
};

Assembly assemble(const Mechanism& m, const Eigen::VectorXd& v, bool with_hessian) {
  Assembly a;
  const auto n = v.size();
  a.g = Eigen::VectorXd::Zero(n);
  if (with_hessian) a.H = Eigen::MatrixXd::Zero(n, n);
  for_each_energy(m, [&](const auto& f, const auto& idx) {
    constexpr int N = std::remove_cvref_t<decltype(f)>::N;
    const Eigen::Matrix<double, N, 1> x = gather(v, idx);
    double e = 0.0;
    Eigen::Matrix<double, N, 1> g;
    Eigen::Matrix<double, N, N> H;
    if (with_hessian) {
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(f)>, HingeEnergy>)
        f.derivatives(x, e, g, &H);  // the hinges lead the assembly: their kinematics in closed form
      else
        detail::second_order<N>(f, x, e, g, H);
    } else if constexpr (std::is_same_v<std::remove_cvref_t<decltype(f)>, HingeEnergy>) {
      f.derivatives(x, e, g, nullptr);
    } else {
      using A1 = detail::Ad1<N>;
      Eigen::Matrix<A1, N, 1> w;
      for (int i = 0; i < N; ++i) w(i) = A1(x(i), Eigen::Matrix<double, N, 1>::Unit(i));
      const A1 r = f(w);
      e = r.value();
      g = r.derivatives();
    }
    a.energy += e;
    for (int i = 0; i < N; ++i) {
      const int I = idx[static_cast<std::size_t>(i)];
      if (I < 0) continue;
      a.g(I) += g(i);
      if (with_hessian)
        for (int j = 0; j < N; ++j) {
          const int J = idx[static_cast<std::size_t>(j)];
          if (J >= 0) a.H(I, J) += H(i, j);
        }
    }
  });
  return a;
}

double energy_only(const Mechanism& m, const Eigen::VectorXd& v) {
  double e = 0.0;
  for_each_energy(m, [&](const auto& f, const auto& idx) { e += f(gather(v, idx)); });
  return e;
}

/// Outputs: the contact forces then the sensors, each as value, gradient and (optionally)
/// Hessian over all variables.
struct Outputs {
  Eigen::VectorXd value;
  Eigen::MatrixXd grad;            // outputs × variables (empty for values only)
  std::vector<Eigen::MatrixXd> H;  // per output, variables × variables (contact forces only)
  bool values_only = false;        // an equilibrium's readings: no derivatives
};

template <int N, class F, std::size_t M>
void output(const F& f, const Eigen::VectorXd& v, const Index<M>& idx, int row, bool hessian, Outputs& o) {
  const Eigen::Matrix<double, N, 1> x = gather(v, idx);
  if (o.values_only) {
    o.value(row) = f(x);  // the same arithmetic as the value part of the derivatives below
    return;
  }
  double val = 0.0;
  Eigen::Matrix<double, N, 1> g;
  Eigen::Matrix<double, N, N> H;
  detail::second_order<N>(f, x, val, g, H);
  o.value(row) = val;
  for (int i = 0; i < N; ++i) {
    const int I = idx[static_cast<std::size_t>(i)];
    if (I < 0) continue;
    o.grad(row, I) += g(i);
    if (hessian)
      for (int j = 0; j < N; ++j) {
        const int J = idx[static_cast<std::size_t>(j)];
        if (J >= 0) o.H[static_cast<std::size_t>(row)](I, J) += H(i, j);
      }
  }
}

Outputs outputs(const Mechanism& m, const Eigen::VectorXd& v, bool hessian, bool values_only = false) {
  const int nc = static_cast<int>(m.contacts.size());
  const int ns = static_cast<int>(m.sensors.size());
  const auto n = v.size();
  Outputs o;
  o.values_only = values_only;
  o.value = Eigen::VectorXd::Zero(nc + ns);
  if (!values_only) o.grad = Eigen::MatrixXd::Zero(nc + ns, n);
  if (hessian) o.H.assign(static_cast<std::size_t>(nc), Eigen::MatrixXd::Zero(n, n));
  for (int k = 0; k < nc; ++k) {
    const Contact& c = m.contacts[static_cast<std::size_t>(k)];
    const Index<10> idx = contact_variables(m, c);
    const ContactEnergy e = contact_energy(m, c);
    output<10>([&](const auto& w) { return e.force(w); }, v, idx, k, hessian, o);
  }
  for (int s = 0; s < ns; ++s) {
    const Sensor& sensor = m.sensors[static_cast<std::size_t>(s)];
    const int row = nc + s;
    switch (sensor.kind) {
      case SensorKind::slider_position: {
        Index<3> idx;
        put_body(sensor.index, &idx[0]);
        const Eigen::Vector2d d = sensor.direction;
        const double off = sensor.offset;
        output<3>(
            [&](const auto& w) {
              using T = typename std::remove_cvref_t<decltype(w)>::Scalar;
              return T(detail::k<T>(d.x()) * w(0) + detail::k<T>(d.y()) * w(1) + detail::k<T>(off));
            },
            v, idx, row, false, o);
        break;
      }
      case SensorKind::hinge_angle: {
        const Hinge& h = m.hinges[static_cast<std::size_t>(sensor.index)];
        const Index<6> idx = pair_variables(h.body_a, h.body_b);
        const double neutral = h.neutral;
        output<6>(
            [&](const auto& w) {
              using T = typename std::remove_cvref_t<decltype(w)>::Scalar;
              return T(w(5) - w(2) - detail::k<T>(neutral));
            },
            v, idx, row, false, o);
        break;
      }
      case SensorKind::link_force: {
        const Hinge& h = m.hinges[static_cast<std::size_t>(sensor.index)];
        const Index<6> idx = pair_variables(h.body_a, h.body_b);
        const HingeEnergy e{&h, m.bodies[static_cast<std::size_t>(h.body_a)].origin, m.bodies[static_cast<std::size_t>(h.body_b)].origin,
                            m.load_dependence};
        const bool link_is_b = sensor.link_body == h.body_b;
        const Eigen::Vector2d o_link = m.bodies[static_cast<std::size_t>(sensor.link_body)].origin;
        const Eigen::Vector2d other = sensor.other_end;
        const Eigen::Vector2d here = h.point;
        output<6>(
            [&](const auto& w) {
              using T = typename std::remove_cvref_t<decltype(w)>::Scalar;
              const detail::V2<T> fb = e.force_on_b(w);
              const detail::V2<T> f = link_is_b ? detail::V2<T>(fb) : detail::V2<T>(-fb);
              const int k = link_is_b ? 3 : 0;
              const detail::V2<T> p_here = detail::place(w(k), w(k + 1), w(k + 2), o_link, here);
              const detail::V2<T> p_other = detail::place(w(k), w(k + 1), w(k + 2), o_link, other);
              const detail::V2<T> axis = p_here - p_other;
              using std::sqrt;
              return T(detail::dot2<T>(f, axis) / sqrt(detail::dot2<T>(axis, axis)));
            },
            v, idx, row, false, o);
        break;
      }
      case SensorKind::strain_gauge: {
        const Hinge& h = m.hinges[static_cast<std::size_t>(sensor.index)];
        const Index<6> idx = pair_variables(h.body_a, h.body_b);
        const HingeEnergy e{&h, m.bodies[static_cast<std::size_t>(h.body_a)].origin, m.bodies[static_cast<std::size_t>(h.body_b)].origin,
                            m.load_dependence};
        const GaugeFit* fit = h.model.gauge(sensor.gauge);  // present: Mechanism::validate
        output<6>(
            [&](const auto& w) {
              using T = typename std::remove_cvref_t<decltype(w)>::Scalar;
              detail::V2<T> d, err;
              T t;
              e.kinematics(w, d, t, err);
              const T axial = e.transmitted(w)(1);  // the force the hinge carries along its bisector
              return T(fit->strain(t, axial, [](double c) { return detail::k<T>(c); }));
            },
            v, idx, row, false, o);
        break;
      }
      case SensorKind::contact_force: {
        o.value(row) = -o.value(sensor.index);
        if (!values_only) o.grad.row(row) = -o.grad.row(sensor.index);
        break;
      }
    }
  }
  return o;
}

double load_scale(const blm::InputVector& u) { return std::max(1.0, u.cwiseAbs().maxCoeff()); }

/// The tangential coordinate s of contact c along its surface and the penetration d, with their
/// gradients and Hessians over the contact's variables.
struct ContactKinematics {
  double d = 0.0, s = 0.0;
  Eigen::Matrix<double, 10, 1> gd, gs;
  Eigen::Matrix<double, 10, 10> Hd, Hs;
};
ContactKinematics contact_kinematics(const Mechanism& m, const Contact& c, const Eigen::VectorXd& v) {
  const ContactEnergy e = contact_energy(m, c);
  const Eigen::Matrix<double, 10, 1> x = gather(v, contact_variables(m, c));
  ContactKinematics k;
  detail::second_order<10>([&](const auto& w) { return e.penetration(w); }, x, k.d, k.gd, k.Hd);
  detail::second_order<10>([&](const auto& w) { return e.tangential(w); }, x, k.s, k.gs, k.Hs);
  return k;
}

/// Adds a tangential contact force f(q) (along the surface, with df/dq over the contact's
/// variables) to the residual r and its Jacobian J: r += f ∂s/∂q, J += ∂s ⊗ ∂f + f ∂²s.
void add_tangential(const Mechanism& m, const Contact& c, const ContactKinematics& k, double force,
                    const Eigen::Matrix<double, 10, 1>& dforce, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  const int nq = m.unknowns();
  const Index<10> idx = contact_variables(m, c);
  for (int i = 0; i < 10; ++i) {
    const int I = idx[static_cast<std::size_t>(i)];
    if (I < 0 || I >= nq) continue;
    r(I) += force * k.gs(i);
    if (J)
      for (int j = 0; j < 10; ++j) {
        const int K = idx[static_cast<std::size_t>(j)];
        if (K >= 0 && K < nq) (*J)(I, K) += k.gs(i) * dforce(j) + force * k.Hs(i, j);
      }
  }
}

/// Newton on a residual (the energy gradient plus the non-conservative forces `add` puts in, with
/// their Jacobian) with a line search on ½‖r‖²: forces that are not a gradient have no energy to
/// descend.
template <class Add>
bool newton_residual(const Mechanism& m, Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u, const SolveOptions& o,
                     int& iterations, double& residual, const Add& add) {
  const int nq = m.unknowns();
  const double tol = o.tolerance * load_scale(u);
  Eigen::VectorXd v = variables(m, q, x, u);
  auto evaluate = [&](const Eigen::VectorXd& w, Eigen::MatrixXd* J) {
    const Assembly a = assemble(m, w, J != nullptr);
    Eigen::VectorXd r = a.g.head(nq);
    if (J) *J = a.H.topLeftCorner(nq, nq);
    add(w, r, J);
    return r;
  };
  Eigen::MatrixXd J;
  Eigen::VectorXd r = evaluate(v, &J);
  for (int it = 0; it < o.max_iterations; ++it) {
    residual = r.norm();
    if (!std::isfinite(residual)) return false;
    if (residual <= tol) {
      q = v.head(nq);
      return true;
    }
    ++iterations;
    const Eigen::VectorXd dq = J.partialPivLu().solve(-r);
    if (!dq.allFinite()) return false;
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 40; ++k, alpha *= 0.5) {
      Eigen::VectorXd trial = v;
      trial.head(nq) += alpha * dq;
      const Eigen::VectorXd rt = evaluate(trial, nullptr);
      if (rt.allFinite() && rt.squaredNorm() <= (1.0 - 1e-4 * alpha) * r.squaredNorm()) {
        v = trial;
        accepted = true;
        break;
      }
    }
    if (!accepted) return false;
    r = evaluate(v, &J);
  }
  residual = r.norm();
  q = v.head(nq);
  return residual <= tol;
}

/// Friction: generalised forces r (added to ∂Π/∂q) and their Jacobian over q.
void add_friction(const Mechanism& m, const Eigen::VectorXd& v, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  const int nq = m.unknowns();
  Eigen::VectorXd v0 = v;
  v0.head(nq).setZero();  // the reference pose, where friction starts to stick
  for (const Contact& c : m.contacts) {
    ContactKinematics k = contact_kinematics(m, c, v);
    if (k.d <= 0.0) continue;
    k.s -= contact_energy(m, c).tangential(gather(v0, contact_variables(m, c)));
    const double limit = m.friction * c.stiffness * k.d;  // μN
    const double ratio = c.stiffness * k.s / limit;
    const double th = std::tanh(ratio), sech2 = 1.0 - th * th;
    const double force = limit * th;                                     // c(s, δ)
    const double c_s = c.stiffness * sech2;                              // ∂c/∂s
    const double c_d = m.friction * c.stiffness * (th - ratio * sech2);  // ∂c/∂δ
    add_tangential(m, c, k, force, c_s * k.gs + c_d * k.gd, r, J);
  }
}

bool newton_friction(const Mechanism& m, Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u, const SolveOptions& o,
                     int& iterations, double& residual) {
  return newton_residual(m, q, x, u, o, iterations, residual,
                         [&](const Eigen::VectorXd& w, Eigen::VectorXd& r, Eigen::MatrixXd* J) { add_friction(m, w, r, J); });
}

/// The return-mapped Coulomb force of contact c for one increment from its history: the trial
/// stretch ξ_tr = ξ_prev + (s − s_prev) gives the trial force k ξ_tr; it sticks while that is
/// within 90 % of μN and slides beyond, where the force goes to ±μN along a C¹ exponential
/// (φ(t) = 1 − 0.1 e^{−(t − 0.9)/0.1} of t = |k ξ_tr|/μN) instead of a kink: Newton crossed the
/// kink of the exact map back and forth without converging (with a knee at 0.98 it still failed
/// next to the thesis gripper's release at f_a = 47 N). The price: a load reversal from sliding
/// slips a little more while t falls through [0.9, 1], at most 0.1·μN/k (the PathFriction test).
struct MappedFriction {
  double force = 0.0, stretch = 0.0;
  Eigen::Matrix<double, 10, 1> dforce = Eigen::Matrix<double, 10, 1>::Zero();
  bool active = false;
};
MappedFriction mapped_friction(const Contact& c, const ContactKinematics& k, double mu, const FrictionHistory& h, std::size_t i) {
  constexpr double a = 0.9;  // where the stick line meets the smoothed slide
  MappedFriction f;
  if (k.d <= 0.0 || !h.touching[i] || mu <= 0.0) return f;
  const double trial = c.stiffness * (h.stretch[i] + (k.s - h.tangential[i]));
  const double limit = mu * c.stiffness * k.d;
  const Eigen::Matrix<double, 10, 1> dtrial = c.stiffness * k.gs, dlimit = mu * c.stiffness * k.gd;
  f.active = true;
  const double t = std::abs(trial) / limit;
  if (t <= a) {
    f.force = trial;
    f.dforce = dtrial;
  } else {
    const double sign = trial > 0.0 ? 1.0 : -1.0;
    const double e = std::exp(-(t - a) / (1.0 - a));
    const double phi = 1.0 - (1.0 - a) * e, dphi = e;
    const Eigen::Matrix<double, 10, 1> dt = (sign * dtrial - t * dlimit) / limit;
    f.force = sign * limit * phi;
    f.dforce = sign * (dlimit * phi + limit * dphi * dt);
  }
  f.stretch = f.force / c.stiffness;
  return f;
}

/// Newton on Π(q) at fixed parameters; returns true on convergence.
bool newton(const Mechanism& m, Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u, const SolveOptions& o,
            int& iterations, double& residual) {
  if (m.friction > 0.0) return newton_friction(m, q, x, u, o, iterations, residual);
  const int nq = m.unknowns();
  const double tol = o.tolerance * load_scale(u);
  Eigen::VectorXd v = variables(m, q, x, u);
  double energy = energy_only(m, v);
  // Newton with the tangent kept while the residual falls by 5x or more per step (the gradient
  // alone costs a sixth of a Hessian); a slower step or a failed line search refreshes it
  Eigen::LLT<Eigen::MatrixXd> llt;
  bool have_tangent = false, refresh = true;
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0; it < o.max_iterations; ++it) {
    const Assembly a = assemble(m, v, refresh);
    const Eigen::VectorXd g = a.g.head(nq);
    residual = g.norm();
    if (!std::isfinite(residual)) return false;
    if (residual <= tol) {
      q = v.head(nq);
      return true;
    }
    if (!refresh && residual > 0.2 * last) {  // the kept tangent has stopped paying: refresh now
      refresh = true;
      --it;
      continue;
    }
    last = residual;
    ++iterations;
    if (refresh) {
      const Eigen::MatrixXd H = a.H.topLeftCorner(nq, nq);
      llt.compute(H);
      double shift = 0.0;
      const double mean = H.diagonal().cwiseAbs().mean();
      while (llt.info() != Eigen::Success) {
        shift = shift == 0.0 ? 1e-10 * mean : 10.0 * shift;
        if (shift > mean) return false;
        llt.compute(H + shift * Eigen::MatrixXd::Identity(nq, nq));
      }
      have_tangent = true;
    }
    const bool fresh = refresh;
    refresh = false;
    const Eigen::VectorXd dq = llt.solve(-g);
    const double slope = g.dot(dq);
    double alpha = 1.0;
    bool accepted = false;
    for (int k = 0; k < 40; ++k, alpha *= 0.5) {
      Eigen::VectorXd trial = v;
      trial.head(nq) += alpha * dq;
      const double e = energy_only(m, trial);
      if (std::isfinite(e) && (e <= energy + 1e-4 * alpha * slope || std::abs(e - energy) <= 1e-13 * std::max(1.0, std::abs(energy)))) {
        v = trial;
        energy = e;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (fresh) return false;
      refresh = true;  // the kept tangent gave no descent: retry with a fresh one
      continue;
    }
    if (alpha < 1.0) refresh = true;
  }
  (void)have_tangent;
  const Assembly a = assemble(m, v, false);
  residual = a.g.head(nq).norm();
  q = v.head(nq);
  return residual <= tol;
}

void fill_outputs(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, Equilibrium& e) {
  const Eigen::VectorXd v = variables(m, e.q, x, u);
  const Outputs o = outputs(m, v, false, true);
  const int nc = static_cast<int>(m.contacts.size());
  e.contact_forces = o.value.head(nc);
  e.sensor_readings = o.value.tail(static_cast<Eigen::Index>(m.sensors.size()));
  e.in_contact.assign(static_cast<std::size_t>(nc), false);
  for (int k = 0; k < nc; ++k) e.in_contact[static_cast<std::size_t>(k)] = e.contact_forces(k) > 0.0;
  e.signed_contact_forces.resize(nc);
  for (int k = 0; k < nc; ++k) {
    const Contact& c = m.contacts[static_cast<std::size_t>(k)];
    e.signed_contact_forces(k) = c.stiffness * contact_energy(m, c).penetration(gather(v, contact_variables(m, c)));
  }
}

}  // namespace

int Mechanism::body_index(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == name) return static_cast<int>(i);
    names += (names.empty() ? "" : ", ") + bodies[i].name;
  }
  throw blm::InputError("body", "\"" + name + "\"", "the bodies are " + names);
}

int Mechanism::hinge_index(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < hinges.size(); ++i) {
    if (hinges[i].name == name) return static_cast<int>(i);
    names += (names.empty() ? "" : ", ") + hinges[i].name;
  }
  throw blm::InputError("hinge", "\"" + name + "\"", "the hinges are " + names);
}

void Mechanism::validate() const {
  const int nb = static_cast<int>(bodies.size());
  auto body_ok = [&](int b, const std::string& field) {
    if (b < 0 || b >= nb) throw blm::InputError(field, std::to_string(b), fmt::format("expected a body index 0..{}", nb - 1));
  };
  if (nb < 2) throw blm::InputError("mechanism.bodies", std::to_string(nb), "a mechanism needs the ground and at least one body");
  std::vector<int> held(static_cast<std::size_t>(nb), 0);
  for (const auto& h : hinges) {
    body_ok(h.body_a, "hinge " + h.name + ".body_a");
    body_ok(h.body_b, "hinge " + h.name + ".body_b");
    if (h.body_a == h.body_b)
      throw blm::InputError("hinge " + h.name, "body " + bodies[static_cast<std::size_t>(h.body_a)].name + " twice",
                            "a hinge joins two different bodies");
    if (!(h.model.k0 > 0.0)) throw blm::InputError("hinge " + h.name + ".stiffness", blm::number(h.model.k0) + " N·m/rad", "must be > 0");
    if (!(h.model.support.determinant() > 0.0 && h.model.support(0, 0) > 0.0))
      throw blm::InputError("hinge " + h.name + ".support", "a matrix that is not positive definite",
                            "the support stiffness must be positive definite");
    ++held[static_cast<std::size_t>(h.body_a)];
    ++held[static_cast<std::size_t>(h.body_b)];
  }
  for (const auto& g : guides) {
    body_ok(g.body_a, "guide " + g.name + ".body_a");
    body_ok(g.body_b, "guide " + g.name + ".body_b");
    if (g.stiffness_along < 0.0 || !(g.stiffness_across > 0.0) || !(g.stiffness_rotation > 0.0))
      throw blm::InputError("guide " + g.name + ".stiffness", "a negative or zero value", "across and rotation > 0, along >= 0");
    ++held[static_cast<std::size_t>(g.body_a)];
    ++held[static_cast<std::size_t>(g.body_b)];
  }
  if (circles < 1 || circles > 1000) throw blm::InputError("object.circles", std::to_string(circles), "expected 1..1000 circles");
  if (contacts.empty()) throw blm::InputError("mechanism.contacts", "none", "a gripper needs at least one contact");
  std::vector<int> touched(static_cast<std::size_t>(circles), 0);
  for (const auto& c : contacts) {
    body_ok(c.body, "contact " + c.name + ".body");
    if (c.body == object)
      throw blm::InputError("contact " + c.name + ".body", bodies[static_cast<std::size_t>(c.body)].name,
                            "the object's circles are the other side of every contact: a contact sits on a body of the gripper");
    if (c.circle < 0 || c.circle >= circles)
      throw blm::InputError("contact " + c.name + ".circle", std::to_string(c.circle + 1), fmt::format("expected a circle 1..{}", circles));
    ++touched[static_cast<std::size_t>(c.circle)];
    if (!(c.radius > 0.0)) throw blm::InputError("contact " + c.name + ".radius", blm::number(c.radius * 1e3) + " mm", "must be > 0");
    if (!(c.stiffness > 0.0)) throw blm::InputError("contact " + c.name + ".stiffness", blm::number(c.stiffness) + " N/m", "must be > 0");
  }
  for (int c = 0; c < circles; ++c)
    if (touched[static_cast<std::size_t>(c)] == 0)
      throw blm::InputError("object.circles[" + std::to_string(c + 1) + "]", "no contact",
                            "every circle of the object needs a contact that touches it (else its parameters are unobservable)");
  body_ok(slider, "mechanism.slider");
  body_ok(object, "mechanism.object");
  if (object == 0 || slider == 0)
    throw blm::InputError("mechanism", "the ground as slider or object", "the slider and the object are moving bodies");
  if (slider == object)
    throw blm::InputError("mechanism.slider", bodies[static_cast<std::size_t>(slider)].name,
                          "the object is not the slider: the actuator drives a body of the gripper");
  for (const auto& a : more_actuators) {
    body_ok(a.body, "actuator " + a.name + ".body");
    if (a.body == 0 || a.body == object)
      throw blm::InputError("actuator " + a.name + ".body", bodies[static_cast<std::size_t>(a.body)].name,
                            "an actuator pushes a moving body of the gripper");
    if (!(std::abs(a.direction.norm() - 1.0) < 1e-9))
      throw blm::InputError("actuator " + a.name + ".direction", blm::number(a.direction.norm()), "expected a unit vector");
  }
  if (!(friction >= 0.0 && friction <= 2.0))
    throw blm::InputError("gripper.friction", blm::number(friction), "expected a Coulomb coefficient in [0, 2]");
  if (!(object_support > 0.0) || !(object_rotation_support > 0.0))
    throw blm::InputError("object.support", blm::number(object_support) + " N/m",
                          "must be > 0 (it keeps the object in place when contacts open)");
  for (int b = 1; b < nb; ++b)
    if (b != object && held[static_cast<std::size_t>(b)] == 0)
      throw blm::InputError("body " + bodies[static_cast<std::size_t>(b)].name, "no hinge or guide",
                            "every body but the object needs a hinge or a guide (the mechanism is under-constrained)");
  // every body but the object must be tied to the ground through a chain of hinges and guides
  std::vector<char> grounded(static_cast<std::size_t>(nb), 0);
  grounded[0] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    const auto join = [&](int a, int b) {
      auto& ga = grounded[static_cast<std::size_t>(a)];
      auto& gb = grounded[static_cast<std::size_t>(b)];
      if (ga != gb) {
        ga = gb = 1;
        grew = true;
      }
    };
    for (const auto& h : hinges) join(h.body_a, h.body_b);
    for (const auto& g : guides) join(g.body_a, g.body_b);
  }
  for (int b = 1; b < nb; ++b)
    if (b != object && !grounded[static_cast<std::size_t>(b)])
      throw blm::InputError("body " + bodies[static_cast<std::size_t>(b)].name, "free",
                            "no chain of hinges and guides ties it to the ground (the mechanism has a free body)");
  for (const auto& s : sensors) {
    const int limit = s.kind == SensorKind::slider_position ? nb
                      : s.kind == SensorKind::contact_force ? static_cast<int>(contacts.size())
                                                            : static_cast<int>(hinges.size());
    if (s.index < 0 || s.index >= limit)
      throw blm::InputError("sensor " + s.name + ".index", std::to_string(s.index), fmt::format("expected 0..{}", limit - 1));
    if (s.kind == SensorKind::link_force) {
      const Hinge& h = hinges[static_cast<std::size_t>(s.index)];
      body_ok(s.link_body, "sensor " + s.name + ".link");
      if (s.link_body != h.body_a && s.link_body != h.body_b)
        throw blm::InputError(
            "sensor " + s.name + ".link", bodies[static_cast<std::size_t>(s.link_body)].name,
            fmt::format("a link force is the force hinge {} passes to one of its two bodies, {} or {}", h.name,
                        bodies[static_cast<std::size_t>(h.body_a)].name, bodies[static_cast<std::size_t>(h.body_b)].name));
    }
    if (s.kind == SensorKind::strain_gauge) {
      const Hinge& h = hinges[static_cast<std::size_t>(s.index)];
      if (!h.model.gauge(s.gauge))
        throw blm::InputError("sensor " + s.name,
                              fmt::format("a gauge on hinge {} (leaf {}, {:g} of its length, side {:+d})", h.name, s.gauge.leaf,
                                          s.gauge.position, s.gauge.side),
                              h.model.fitted_range > 0.0 ? "its hinge model was not characterised with this gauge"
                                                         : "a [[springs]] hinge has no leaves to carry a gauge; use a TFCH [[hinges]]");
    }
  }
}

std::pair<Eigen::Vector2d, double> hinge_state(const Mechanism& m, const Eigen::VectorXd& q, int index) {
  const Hinge& h = m.hinges[static_cast<std::size_t>(index)];
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
  if (h.body_a != 0) v.head<3>() = q.segment<3>(dof(h.body_a));
  if (h.body_b != 0) v.tail<3>() = q.segment<3>(dof(h.body_b));
  const double beta = h.bisector + v(2);
  const Eigen::Vector2d ey(std::cos(beta), std::sin(beta)), ex(std::sin(beta), -std::cos(beta));
  const Eigen::Vector2d delta = body_point(m, q, h.body_b, h.point) - body_point(m, q, h.body_a, h.point);
  return {Eigen::Vector2d(ex.dot(delta), ey.dot(delta)), v(5) - v(2)};
}

std::vector<HingeBeyondFit> hinges_beyond_fit(const Mechanism& m, const Eigen::VectorXd& q) {
  std::vector<HingeBeyondFit> out;
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const Hinge& h = m.hinges[i];
    const double deflection = hinge_state(m, q, static_cast<int>(i)).second - h.neutral;
    // (a relative margin: a curve fitted on ±20° covers 20° itself)
    if (h.model.fitted_range > 0.0 && std::abs(deflection) > h.model.fitted_range * (1.0 + 1e-9))
      out.push_back({h.name, deflection, h.model.fitted_range});
  }
  return out;
}

SupportLoad support_load(const Mechanism& m, const Equilibrium& e, const blm::InputVector& u) {
  SupportLoad s;
  const int d = dof(m.object);
  if (d < 0 || e.q.size() < d + 3) return s;
  s.force = -m.object_support * e.q.segment<2>(d);  // the spring's force on the object
  s.moment = -m.object_rotation_support * e.q(d + 2);
  const double pull = u.size() >= 2 ? u.head<2>().norm() : 0.0;
  const double scale = pull > 0.0 ? pull : (e.contact_forces.size() ? e.contact_forces.maxCoeff() : 0.0);
  s.share = scale > 0.0 ? s.force.norm() / scale : 0.0;
  return s;
}

HingeModel mirrored(const HingeModel& h) {
  HingeModel m = h;
  m.m2 = -h.m2;
  m.a1 = Eigen::Vector2d(h.a1.x(), -h.a1.y());
  m.a2 = Eigen::Vector2d(-h.a2.x(), h.a2.y());
  m.a3 = Eigen::Vector2d(h.a3.x(), -h.a3.y());
  m.a4 = Eigen::Vector2d(-h.a4.x(), h.a4.y());
  m.support(0, 1) = -h.support(0, 1);
  m.support(1, 0) = -h.support(1, 0);
  // C'(θ) = M C(−θ) M with M = diag(−1, 1): the θ^k terms by (−1)^k, C_xy's with the sign again
  for (std::size_t k = 0; k < m.compliance.size(); ++k) {
    const double odd = k % 2 == 0 ? -1.0 : 1.0;  // (−1)^(k+1)
    m.compliance[k] = Eigen::Vector3d(odd * h.compliance[k](0), -odd * h.compliance[k](1), odd * h.compliance[k](2));
  }
  // a gauge seen in the mirror: the other leaf, the other face, the deflection reversed
  for (auto& g : m.gauges) {
    g.where = g.where.mirrored();
    g.coefficients(0) = -g.coefficients(0);
    g.coefficients(2) = -g.coefficients(2);
    g.load_coefficients(1) = -g.load_coefficients(1);
    g.load_coefficients(3) = -g.load_coefficients(3);
  }
  return m;
}

Eigen::Vector2d body_point(const Mechanism& m, const Eigen::VectorXd& q, int body, const Eigen::Vector2d& point) {
  if (body == 0) return point;
  const int d = dof(body);
  return detail::place(q(d), q(d + 1), q(d + 2), m.bodies[static_cast<std::size_t>(body)].origin, point);
}

Eigen::MatrixX2d circle_centres(const Mechanism& m, const blm::ParamVector& x, const Eigen::VectorXd& q) {
  const int d = dof(m.object);
  const double c = std::cos(q(d + 2)), s = std::sin(q(d + 2));
  Eigen::MatrixX2d out(m.circles, 2);
  // with a reference point: (x_o, y_o) + R(x_i, y_i); without: p + R((x_i, y_i) − p) about the object's origin p
  const Eigen::Vector2d p = m.reference_point ? Eigen::Vector2d(x(0), x(1)) : m.bodies[static_cast<std::size_t>(m.object)].origin;
  const int first = m.reference_point ? 2 : 0;
  for (int i = 0; i < m.circles; ++i) {
    const double xi = x(first + 2 * i) - (m.reference_point ? 0.0 : p.x()), yi = x(first + 1 + 2 * i) - (m.reference_point ? 0.0 : p.y());
    out(i, 0) = p.x() + q(d) + c * xi - s * yi;
    out(i, 1) = p.y() + q(d + 1) + s * xi + c * yi;
  }
  return out;
}

double potential_energy(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u) {
  return energy_only(m, variables(m, q, x, u));
}

void energy_derivatives(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        Eigen::VectorXd& gradient, Eigen::MatrixXd* hessian) {
  const int nq = m.unknowns();
  const Assembly a = assemble(m, variables(m, q, x, u), hessian != nullptr);
  gradient = a.g.head(nq);
  if (hessian) *hessian = a.H.topLeftCorner(nq, nq);
}

Eigen::MatrixXd parameter_hessian(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u) {
  const int nq = m.unknowns();
  const Assembly a = assemble(m, variables(m, q, x, u), true);
  return a.H.topRightCorner(nq, a.H.cols() - nq);
}

void output_derivatives(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        Eigen::VectorXd& values, Eigen::MatrixXd& gradient) {
  Outputs o = outputs(m, variables(m, q, x, u), false);
  values = std::move(o.value);
  gradient = std::move(o.grad);
}

void equilibrium_residual(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                          Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  const int nq = m.unknowns();
  const Eigen::VectorXd v = variables(m, q, x, u);
  const Assembly a = assemble(m, v, J != nullptr);
  r = a.g.head(nq);
  if (J) *J = a.H.topLeftCorner(nq, nq);
  if (m.friction > 0.0) add_friction(m, v, r, J);
}

Eigen::MatrixXd equilibrium_tangent(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                                    const Eigen::MatrixXd& residual_rates) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  equilibrium_residual(m, q, x, u, r, &J);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
  if (!(lu.rcond() > 1e-14))
    throw flexgrip::InputError(fmt::format(
        "equilibrium_tangent: the tangent of the mechanism is singular at this state (reciprocal condition {:.2g})", lu.rcond()));
  return -lu.solve(residual_rates);
}

double hinge_rotational_moment(const Mechanism& m, const Eigen::VectorXd& q, int index, Eigen::VectorXd* gradient) {
  const Hinge& h = m.hinges[static_cast<std::size_t>(index)];
  const Index<6> idx = pair_variables(h.body_a, h.body_b);
  const HingeEnergy e{&h, m.bodies[static_cast<std::size_t>(h.body_a)].origin, m.bodies[static_cast<std::size_t>(h.body_b)].origin,
                      m.load_dependence};
  const Eigen::Matrix<double, 6, 1> x = gather(q, idx);
  using A1 = detail::Ad1<6>;
  Eigen::Matrix<A1, 6, 1> w;
  for (int i = 0; i < 6; ++i) w(i) = A1(x(i), Eigen::Matrix<double, 6, 1>::Unit(i));
  const A1 r = e.rotational_moment(w);
  if (gradient) {
    *gradient = Eigen::VectorXd::Zero(q.size());
    for (int i = 0; i < 6; ++i)
      if (idx[static_cast<std::size_t>(i)] >= 0) (*gradient)(idx[static_cast<std::size_t>(i)]) += r.derivatives()(i);
  }
  return r.value();
}

Equilibrium evaluate_state(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u) {
  Equilibrium e;
  e.q = q;
  e.converged = true;
  fill_outputs(m, x, u, e);
  return e;
}

void check_object(const Mechanism& m, const blm::ParamVector& x) {
  if (x.size() != m.param_count())
    throw blm::InputError(
        "object.x", std::to_string(x.size()) + " parameters",
        fmt::format("expected {} ({}two per circle of {})", m.param_count(), m.reference_point ? "x_o, y_o and " : "", m.circles));
  if (!x.allFinite()) throw blm::InputError("object.x", "a value that is not finite", "every object parameter must be a finite length");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(m.unknowns());
  const auto centres = circle_centres(m, x, q);
  for (const auto& c : m.contacts) {
    const Eigen::Vector2d centre = centres.row(c.circle).transpose();
    const double penetration = c.radius - c.normal.dot(centre - c.point);
    if (penetration > 0.5 * c.radius)
      throw blm::InputError("object.x", fmt::format("circle {} at ({:.1f}, {:.1f}) mm", c.circle + 1, 1e3 * centre.x(), 1e3 * centre.y()),
                            fmt::format("the object does not fit: it reaches {:.1f} mm through the {} surface (at most half its radius, "
                                        "{:.1f} mm); the object, or contact {}'s point, normal or radius, is misplaced",
                                        1e3 * penetration, c.name, 0.5e3 * c.radius, c.name));
  }
}

Equilibrium solve_equilibrium(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium* start,
                              const blm::ParamVector* start_x, const blm::InputVector* start_u, const SolveOptions& o) {
  Equilibrium e;
  const int nq = m.unknowns();
  const bool warm = start != nullptr && start->q.size() == nq && start->converged;
  Eigen::VectorXd q = warm ? start->q : m.initial_state.size() == nq ? m.initial_state : Eigen::VectorXd::Zero(nq);
  if (x.size() != m.param_count() || u.size() != m.input_count()) {
    e.message = fmt::format("{} object parameters and {} inputs given; the mechanism has {} and {}", x.size(), u.size(), m.param_count(),
                            m.input_count());
    e.q = q;
    e.contact_forces = blm::ForceVector::Zero(static_cast<Eigen::Index>(m.contacts.size()));
    return e;
  }
  if (!x.allFinite() || !u.allFinite()) {
    e.message = "object parameters or inputs are not finite";
    e.q = q;
    e.contact_forces = blm::ForceVector::Zero(static_cast<Eigen::Index>(m.contacts.size()));
    return e;
  }
  double residual = 0.0;
  // a stationary point with a hinge turned beyond ±90° is no equilibrium of a flexure (its leaves
  // would cross), only of the polynomials its model extrapolates: a failed step
  bool beyond_reach = false;
  const auto solve = [&](Eigen::VectorXd& t, const blm::ParamVector& xs, const blm::InputVector& us) {
    if (!newton(m, t, xs, us, o, e.iterations, residual)) return false;
    for (std::size_t i = 0; i < m.hinges.size(); ++i)
      if (std::abs(hinge_state(m, t, static_cast<int>(i)).second - m.hinges[i].neutral) > 0.5 * std::numbers::pi) {
        beyond_reach = true;
        return false;
      }
    return true;
  };
  Eigen::VectorXd trial = q;
  if (solve(trial, x, u)) {
    e.converged = true;
    e.q = trial;
  } else {
    // continuation: from the start's parameters (or from no load) to (x, u)
    const blm::ParamVector x0 = warm && start_x ? *start_x : x;
    const blm::InputVector u0 = warm && start_u ? *start_u : blm::InputVector::Zero(u.size());
    double at = 0.0, step = 0.125;
    int steps = 0;
    while (at < 1.0 && steps < o.max_load_steps) {
      const double next = std::min(1.0, at + step);
      const blm::ParamVector xs = x0 + next * (x - x0);
      const blm::InputVector us = u0 + next * (u - u0);
      trial = q;
      if (solve(trial, xs, us)) {
        q = trial;
        at = next;
        step = std::min(0.5, 1.5 * step);
      } else {
        step *= 0.5;
        if (step < 1e-4) break;
      }
      ++steps;
    }
    e.q = q;
    e.converged = at >= 1.0;
    if (!e.converged) {
      // where the gripper had got to: its most deflected hinge, and whether beyond its model's fit
      std::string beyond;
      double worst = 0.0;
      for (std::size_t i = 0; at > 0.0 && i < m.hinges.size(); ++i) {
        const Hinge& h = m.hinges[i];
        const double deflection = hinge_state(m, q, static_cast<int>(i)).second - h.neutral;
        if (std::abs(deflection) <= worst) continue;
        worst = std::abs(deflection);
        constexpr double deg = 180.0 / std::numbers::pi;
        beyond = fmt::format("; there hinge \"{}\" had turned {:.1f}°", h.name, deflection * deg);
        if (h.model.fitted_range > 0.0 && worst > h.model.fitted_range * (1.0 + 1e-9))
          beyond += fmt::format(", beyond the ±{:.0f}° its model is fitted over", h.model.fitted_range * deg);
      }
      // and what the model could no longer describe there (a toggle, a torn hinge, ...)
      if (at > 0.0 && q.allFinite())
        if (const auto limits = model_limits(m, q); !limits.empty())
          beyond += "; there " + limits.front().message +
                    (limits.size() > 1 ? fmt::format(" (and {} more limit{})", limits.size() - 1, limits.size() > 2 ? "s" : "") : "");
      e.message = fmt::format(
          "no equilibrium found: continuation reached {:.1f} % of the way to the requested (x, u) after {} steps; "
          "last residual {}{}{}",
          100.0 * at, steps,
          std::isfinite(residual) ? fmt::format("{:.3g} N", residual) : std::string("not finite (the model left its range)"), beyond,
          beyond_reach ? "; beyond it a hinge would turn past ±90°" : "");
    }
  }
  e.residual = residual;
  fill_outputs(m, x, u, e);
  if (!e.converged && !e.q.allFinite()) e.q.setZero();
  return e;
}

void label_blm(const Mechanism& m, blm::BlmModel& b) {
  b.actuator = actuator_input;
  b.contact_names.clear();
  for (const auto& c : m.contacts) b.contact_names.push_back(c.name);
  b.param_names = blm::object_param_names(m.circles, m.reference_point);
  b.input_names = {"f_e,x", "f_e,y", "f_a"};
  for (const auto& act : m.more_actuators) b.input_names.push_back(act.name);
  b.sensor_names.clear();
  for (const auto& s : m.sensors) b.sensor_names.push_back(s.name);
}

blm::BlmModel linearise(const Mechanism& m, const blm::ParamVector& x_bar, const blm::InputVector& u_bar, const Equilibrium& at,
                        const std::string& name) {
  if (!at.converged) throw flexgrip::NoConvergence("linearise: the equilibrium did not converge: " + at.message);
  if (m.friction > 0.0)
    throw flexgrip::InputError("linearise: friction is on; the BLM is regenerated from the frictionless PRBM (docs/gripper-model.md)");
  const int nq = m.unknowns();
  const int nx = m.param_count(), nu = m.input_count(), n_p = nx + nu;
  const Eigen::VectorXd v = variables(m, at.q, x_bar, u_bar);
  const auto n = v.size();
  const Assembly a = assemble(m, v, true);
  const Eigen::MatrixXd Hqq = a.H.topLeftCorner(nq, nq);
  const Eigen::MatrixXd Hqp = a.H.topRightCorner(nq, n_p);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Hqq);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-14 * ldlt.vectorD().cwiseAbs().maxCoeff()))
    throw flexgrip::InputError("linearise: the tangent of the mechanism is singular at this equilibrium (an unconstrained motion)");
  // first order: dq/dp = −H_qq⁻¹ H_qp; directions in all variables V = [dq/dp; I]
  Eigen::MatrixXd V(n, n_p);
  V.topRows(nq) = -ldlt.solve(Hqp);
  V.bottomRows(n_p).setIdentity();
  const Outputs o = outputs(m, v, true);
  const int nc = static_cast<int>(m.contacts.size());
  const Eigen::MatrixXd dy = o.grad * V;  // outputs × parameters

  blm::BlmModel b;
  b.name = name;
  b.x_bar = x_bar;
  b.u_bar = u_bar;
  b.f_bar = o.value.head(nc);
  b.J_f = dy.topLeftCorner(nc, nx);
  b.L_f = dy.block(0, nx, nc, nu);
  b.s_bar = o.value.tail(static_cast<Eigen::Index>(m.sensors.size()));
  b.J_z = dy.bottomLeftCorner(static_cast<Eigen::Index>(m.sensors.size()), nx);
  label_blm(m, b);

  // second order in (f_a, x_j): q_aj = −H⁻¹ (Π_vvv[v_a, v_j])_q ;  f_aj = f_vv[v_a, v_j] + f_q q_aj
  const Eigen::VectorXd va = V.col(nx + b.actuator);
  const Eigen::MatrixXd Vx = V.leftCols(nx);
  Eigen::MatrixXd third = Eigen::MatrixXd::Zero(n, nx);
  for_each_energy(m, [&](const auto& f, const auto& idx) {
    constexpr int N = std::remove_cvref_t<decltype(f)>::N;
    const Eigen::Matrix<double, N, 1> x = gather(v, idx);
    const Eigen::Matrix<double, N, 1> dir = gather(va, idx);
    if (dir.cwiseAbs().maxCoeff() == 0.0) return;
    const Eigen::Matrix<double, N, N> dH = detail::hessian_rate<N>(f, x, dir);
    Eigen::MatrixXd Vs(N, nx);
    for (int i = 0; i < N; ++i) {
      const int I = idx[static_cast<std::size_t>(i)];
      if (I < 0)
        Vs.row(i).setZero();
      else
        Vs.row(i) = Vx.row(I);
    }
    const Eigen::MatrixXd c = dH * Vs;
    for (int i = 0; i < N; ++i) {
      const int I = idx[static_cast<std::size_t>(i)];
      if (I >= 0) third.row(I) += c.row(i);
    }
  });
  const Eigen::MatrixXd q_aj = -ldlt.solve(third.topRows(nq));
  b.H_f.resize(nc, nx);
  for (int k = 0; k < nc; ++k) {
    const Eigen::MatrixXd& Hk = o.H[static_cast<std::size_t>(k)];
    const Eigen::RowVectorXd fvv = va.transpose() * Hk * Vx;
    b.H_f.row(k) = fvv + o.grad.row(k).head(nq) * q_aj;
  }
  return b;
}

FrictionHistory stick_where_closed(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& e) {
  FrictionHistory h;
  const Eigen::VectorXd v = variables(m, e.q, x, u);
  for (const Contact& c : m.contacts) {
    const ContactKinematics k = contact_kinematics(m, c, v);
    h.stretch.push_back(0.0);
    h.tangential.push_back(k.s);
    h.touching.push_back(k.d > 0.0);
  }
  return h;
}

namespace {

void check_history(const Mechanism& m, const std::vector<double>& mu, const FrictionHistory& history) {
  const std::size_t nc = m.contacts.size();
  if (mu.size() != nc || history.stretch.size() != nc || history.tangential.size() != nc || history.touching.size() != nc)
    throw std::invalid_argument(fmt::format("path friction: {} friction coefficients and a history of {} contacts for a mechanism of {}",
                                            mu.size(), history.stretch.size(), nc));
}

/// The Coulomb forces of an increment mapped from the history, at the variables w.
void add_path_friction(const Mechanism& m, const Eigen::VectorXd& w, const std::vector<double>& mu, const FrictionHistory& history,
                       Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const Contact& c = m.contacts[i];
    if (mu[i] <= 0.0 || !history.touching[i]) continue;
    const ContactKinematics k = contact_kinematics(m, c, w);
    const MappedFriction f = mapped_friction(c, k, mu[i], history, i);
    if (f.active) add_tangential(m, c, k, f.force, f.dforce, r, J);
  }
}

Mechanism without_friction(const Mechanism& m) {
  Mechanism plain = m;
  plain.friction = 0.0;  // the energy's gradient; friction comes from the history
  return plain;
}

}  // namespace

void increment_residual(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                        const std::vector<double>& mu, const FrictionHistory& history, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
  check_history(m, mu, history);
  const int nq = m.unknowns();
  const Eigen::VectorXd v = variables(m, q, x, u);
  const Assembly a = assemble(without_friction(m), v, J != nullptr);
  r = a.g.head(nq);
  if (J) *J = a.H.topLeftCorner(nq, nq);
  add_path_friction(m, v, mu, history, r, J);
}

void accept_increment(const Mechanism& m, const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                      const std::vector<double>& mu, FrictionHistory& history) {
  check_history(m, mu, history);
  const Eigen::VectorXd v = variables(m, q, x, u);
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const Contact& c = m.contacts[i];
    const ContactKinematics k = contact_kinematics(m, c, v);
    const MappedFriction f = mapped_friction(c, k, mu[i], history, i);
    history.stretch[i] = k.d > 0.0 && history.touching[i] ? f.stretch : 0.0;
    history.tangential[i] = k.s;
    history.touching[i] = k.d > 0.0;
  }
}

Equilibrium solve_increment(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& from,
                            const std::vector<double>& mu, FrictionHistory& history, const SolveOptions& o) {
  check_history(m, mu, history);
  if (from.q.size() != m.unknowns())
    throw std::invalid_argument(fmt::format("solve_increment: a start of {} unknowns for a mechanism of {}", from.q.size(), m.unknowns()));
  Equilibrium e;
  const Mechanism plain = without_friction(m);
  Eigen::VectorXd q = from.q;
  double residual = 0.0;
  e.converged = newton_residual(
      plain, q, x, u, o, e.iterations, residual,
      [&](const Eigen::VectorXd& w, Eigen::VectorXd& r, Eigen::MatrixXd* J) { add_path_friction(plain, w, mu, history, r, J); });
  e.q = q;
  e.residual = residual;
  fill_outputs(plain, x, u, e);
  if (!e.converged) {
    e.message = fmt::format("no equilibrium for this increment: last residual {:.3g} N", residual);
    return e;
  }
  // the increment is accepted: each contact's stretch is its mapped one; a contact that closed
  // in it sticks where it is now
  accept_increment(plain, q, x, u, mu, history);
  return e;
}

}  // namespace flexgrip::reduction
