#include "reduction/gripper_hold.hpp"
#include "errors/errors.hpp"

#include "reduction/ida_solver.hpp"

#include <Eigen/Dense>

#include <stdexcept>
#include <string>

namespace flexgrip::reduction {

Mechanism relaxed(const Mechanism& m, double factor) {
  Mechanism r = m;
  for (auto& h : r.hinges) {
    h.model.k0 *= factor;
    h.model.m2 *= factor;
    h.model.m3 *= factor;
    // the support and the path (and with it the load dependence, geometry) are the elastic ones
  }
  return r;
}

namespace {

/// Quasi-linear viscoelastic hinges (Fung): M = g∞·M_e(q) + Σ m_i with m_i' = −m_i/τ_i +
/// g_i·dM_e/dt, M_e the elastic rotational moment (with its nonlinearity and load dependence).
/// y = (q, m_{h,i}); F_q = ∂Π∞/∂q + Σ m ∂t_h/∂q, F_m = m' + m/τ − g_i ∇M_e·q'.
struct Hold {
  const Mechanism* elastic;  // hinges scaled by g∞ (and, position mode, the slider held)
  const Mechanism* full;     // the elastic hinges, for M_e
  blm::ParamVector x;
  blm::InputVector u;
  std::vector<double> tau, g;
  int nq = 0, nh = 0, nt = 0;
  Eigen::MatrixXd B;  // nq × nh: ∂t_h/∂q (±1 on the φ of body b and a)
  long jacobians = 0;
  detail::CscPattern pattern;  // the Jacobian's structure (KLU)
};

int residual(sunrealtype, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
  auto& h = *static_cast<Hold*>(data);
  const Eigen::Map<const Eigen::VectorXd> y(N_VGetArrayPointer(yy), h.nq + h.nh * h.nt);
  const Eigen::Map<const Eigen::VectorXd> d(N_VGetArrayPointer(yp), h.nq + h.nh * h.nt);
  Eigen::Map<Eigen::VectorXd> r(N_VGetArrayPointer(rr), h.nq + h.nh * h.nt);
  Eigen::VectorXd g;
  energy_derivatives(*h.elastic, y.head(h.nq), h.x, h.u, g, nullptr);
  Eigen::VectorXd msum = Eigen::VectorXd::Zero(h.nh);
  for (int j = 0; j < h.nh; ++j)
    for (int i = 0; i < h.nt; ++i) msum(j) += y(h.nq + j * h.nt + i);
  r.head(h.nq) = g + h.B * msum;
  Eigen::VectorXd dM;
  for (int j = 0; j < h.nh; ++j) {
    (void)hinge_rotational_moment(*h.full, y.head(h.nq), j, &dM);
    const double rate = dM.dot(d.head(h.nq));  // dM_e/dt
    for (int i = 0; i < h.nt; ++i) {
      const int k = h.nq + j * h.nt + i;
      r(k) = d(k) + y(k) / h.tau[static_cast<std::size_t>(i)] - h.g[static_cast<std::size_t>(i)] * rate;
    }
  }
  return g.allFinite() ? 0 : 1;  // a recoverable error: IDA retries with a smaller step
}

int jacobian(sunrealtype, sunrealtype cj, N_Vector yy, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto& h = *static_cast<Hold*>(data);
  ++h.jacobians;
  const int n = h.nq + h.nh * h.nt;
  const Eigen::Map<const Eigen::VectorXd> y(N_VGetArrayPointer(yy), n);
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  energy_derivatives(*h.elastic, y.head(h.nq), h.x, h.u, g, &H);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  M.topLeftCorner(h.nq, h.nq) = H;
  Eigen::VectorXd dM;
  for (int j = 0; j < h.nh; ++j) {
    (void)hinge_rotational_moment(*h.full, y.head(h.nq), j, &dM);  // the term in ∂²M_e·q' is left out
    for (int i = 0; i < h.nt; ++i) {
      const int k = h.nq + j * h.nt + i;
      M.block(0, k, h.nq, 1) = h.B.col(j);
      M.block(k, 0, 1, h.nq) = -cj * h.g[static_cast<std::size_t>(i)] * dM.transpose();
      M(k, k) = 1.0 / h.tau[static_cast<std::size_t>(i)] + cj;
    }
  }
  detail::store_jacobian(M, J, h.pattern);
  return 0;
}

}  // namespace

HoldResult hold_grasp(const Mechanism& m, const fem::PronySeries& prony, const blm::ParamVector& x, const blm::InputVector& u,
                      HoldMode mode, const std::vector<double>& times, HoldLinearSolver linear) {
  const auto solver = linear == HoldLinearSolver::klu ? detail::IdaLinearSolver::klu : detail::IdaLinearSolver::dense;
  prony.validate("creep");
  for (std::size_t k = 0; k < times.size(); ++k)
    if (!(times[k] > 0.0) || (k > 0 && !(times[k] > times[k - 1])))
      throw flexgrip::InputError("hold: the times must be > 0 s and increasing");
  if (m.friction > 0.0) throw flexgrip::InputError("hold: friction is not supported over time; set gripper.friction = 0");
  // t = 0⁺: the elastic grasp
  const Equilibrium start = solve_equilibrium(m, x, u);
  if (!start.converged) throw flexgrip::NoConvergence("hold: the grasp has no equilibrium: " + start.message);
  Mechanism held = relaxed(m, prony.long_term());
  const double slider_y = start.q(3 * (m.slider - 1) + 1);
  if (mode == HoldMode::position) {
    Guide lock;
    lock.name = "actuator held";
    lock.body_a = 0;
    lock.body_b = m.slider;
    lock.direction = -m.actuation;
    lock.stiffness_along = 1e7;
    // preloaded so that at t = 0⁺ it pushes with the actuator force: k·(s − rest) = f_a
    lock.rest = -(m.actuation.dot(Eigen::Vector2d(start.q(3 * (m.slider - 1)), slider_y))) - u(actuator_input) / lock.stiffness_along;
    held.guides.push_back(lock);
  }
  Hold h;
  h.elastic = &held;
  h.x = x;
  h.u = u;
  if (mode == HoldMode::position) h.u(actuator_input) = 0.0;  // the lock carries the load from now on
  h.tau = prony.times;
  h.g = prony.weights;
  h.nq = m.unknowns();
  h.nh = static_cast<int>(m.hinges.size());
  h.nt = static_cast<int>(prony.times.size());
  h.B = Eigen::MatrixXd::Zero(h.nq, h.nh);
  for (int j = 0; j < h.nh; ++j) {
    const auto& hinge = m.hinges[static_cast<std::size_t>(j)];
    if (hinge.body_b != 0) h.B(3 * (hinge.body_b - 1) + 2, j) = 1.0;
    if (hinge.body_a != 0) h.B(3 * (hinge.body_a - 1) + 2, j) = -1.0;
  }
  h.full = &m;
  const int n = h.nq + h.nh * h.nt;
  // consistent initial state at t = 0⁺: the arms carry g_i·M_e; q adjusted so that F_q = 0 (the
  // split leaves out the load dependence's translational part), then the rates from dF_q/dt = 0
  Eigen::VectorXd y0(n), yp0 = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd q = start.q;
  std::vector<Eigen::VectorXd> grads(static_cast<std::size_t>(h.nh));
  auto set_arms = [&](const Eigen::VectorXd& state) {
    for (int j = 0; j < h.nh; ++j) {
      const double Me = hinge_rotational_moment(m, state, j, &grads[static_cast<std::size_t>(j)]);
      for (int i = 0; i < h.nt; ++i) y0(h.nq + j * h.nt + i) = h.g[static_cast<std::size_t>(i)] * Me;
    }
  };
  auto tangent = [&](const Eigen::MatrixXd& H) {
    Eigen::MatrixXd K = H;
    for (int j = 0; j < h.nh; ++j) K += (1.0 - prony.long_term()) * h.B.col(j) * grads[static_cast<std::size_t>(j)].transpose();
    return K;
  };
  for (int it = 0; it < 30; ++it) {
    set_arms(q);
    Eigen::VectorXd g;
    Eigen::MatrixXd H;
    energy_derivatives(held, q, x, h.u, g, &H);
    Eigen::VectorXd msum = Eigen::VectorXd::Zero(h.nh);
    for (int j = 0; j < h.nh; ++j)
      for (int i = 0; i < h.nt; ++i) msum(j) += y0(h.nq + j * h.nt + i);
    const Eigen::VectorXd F = g + h.B * msum;
    if (F.norm() < 1e-10 * std::max(1.0, u.cwiseAbs().maxCoeff())) break;
    q += tangent(H).partialPivLu().solve(-F);
  }
  set_arms(q);
  y0.head(h.nq) = q;
  {
    Eigen::VectorXd g, relax = Eigen::VectorXd::Zero(h.nq);
    Eigen::MatrixXd H;
    energy_derivatives(held, q, x, h.u, g, &H);
    for (int j = 0; j < h.nh; ++j)
      for (int i = 0; i < h.nt; ++i) relax += h.B.col(j) * (y0(h.nq + j * h.nt + i) / h.tau[static_cast<std::size_t>(i)]);
    yp0.head(h.nq) = tangent(H).partialPivLu().solve(relax);
    for (int j = 0; j < h.nh; ++j) {
      const double rate = grads[static_cast<std::size_t>(j)].dot(yp0.head(h.nq));
      for (int i = 0; i < h.nt; ++i) {
        const int k = h.nq + j * h.nt + i;
        yp0(k) = h.g[static_cast<std::size_t>(i)] * rate - y0(k) / h.tau[static_cast<std::size_t>(i)];
      }
    }
  }

  // the Jacobian's structure: the PRBM's Hessian block, each arm's moment into its hinge's two
  // bodies' rotations (B), each arm's rate row on those bodies' coordinates, the diagonal
  detail::SparsityPattern pattern;
  for (int r = 0; r < h.nq; ++r)
    for (int c = 0; c < h.nq; ++c) pattern.emplace_back(r, c);
  for (int j = 0; j < h.nh; ++j) {
    const auto& hinge = m.hinges[static_cast<std::size_t>(j)];
    for (int i = 0; i < h.nt; ++i) {
      const int k = h.nq + j * h.nt + i;
      for (int body : {hinge.body_a, hinge.body_b}) {
        if (body == 0) continue;
        pattern.emplace_back(3 * (body - 1) + 2, k);
        for (int c = 0; c < 3; ++c) pattern.emplace_back(k, 3 * (body - 1) + c);
      }
    }
  }
  h.pattern = detail::csc_pattern(n, std::move(pattern));
  detail::IdaSolver ida(n, residual, jacobian, &h, y0, yp0, 1e-6, 1e-10, 20000, solver, &h.pattern);

  HoldResult out;
  auto record = [&](double t) {
    const auto y = ida.y();
    const Equilibrium e = evaluate_state(m, y.head(h.nq), x, h.u);
    HoldState s;
    s.time = t;
    s.contact_forces = e.contact_forces;
    s.sensor_readings = e.sensor_readings;
    if (mode == HoldMode::force) {
      s.actuator_force = u(actuator_input);
    } else {
      const double along = -m.actuation.dot(Eigen::Vector2d(y(3 * (m.slider - 1)), y(3 * (m.slider - 1) + 1)));
      s.actuator_force = held.guides.back().stiffness_along * (along - held.guides.back().rest);
    }
    out.states.push_back(s);
  };
  record(0.0);
  for (double t : times) {
    ida.advance(t);
    record(t);
  }
  out.steps = ida.steps();
  out.residual_evaluations = ida.residual_evaluations();
  out.jacobian_evaluations = h.jacobians;
  out.jacobian_nonzeros = ida.jacobian_nonzeros();
  return out;
}

}  // namespace flexgrip::reduction
