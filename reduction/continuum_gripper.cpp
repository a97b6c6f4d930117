#include "reduction/continuum_gripper.hpp"

#include "errors/errors.hpp"
#include "fem/strain_gauge.hpp"
#include "fem/threads.hpp"
#include "reduction/mechanism_elements.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <thread>

namespace flexgrip::reduction {

namespace {

using detail::HingePose;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Index of body b's first pose variable in q (−1: the ground).
int first_dof(int body) { return body == 0 ? -1 : 3 * (body - 1); }

/// The two bodies' poses of a hinge, (q_a, q_b), zero for the ground.
Vector6d pair_state(const Hinge& h, const Eigen::VectorXd& q) {
  Vector6d v = Vector6d::Zero();
  if (h.body_a != 0) v.head<3>() = q.segment<3>(first_dof(h.body_a));
  if (h.body_b != 0) v.tail<3>() = q.segment<3>(first_dof(h.body_b));
  return v;
}

/// S: the design frame from the mechanism hinge's (mirrored: x ↦ −x, θ ↦ −θ).
Eigen::Vector3d frame_signs(const Hinge& h) { return h.mirrored ? Eigen::Vector3d(-1.0, 1.0, -1.0) : Eigen::Vector3d::Ones(); }

/// Runs body(k) for k in [0, n) on `threads` threads (OpenBLAS held at one meanwhile); the first
/// exception, by k, is rethrown after all have finished.
template <class Body>
void for_each_hinge(int n, int threads, const Body& body) {
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(n));
  const auto run = [&](int k) {
    try {
      body(k);
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  };
  const int t = std::max(1, std::min(threads, n));
  if (t == 1) {
    for (int k = 0; k < n; ++k) run(k);
  } else {
    const fem::BlasThreads one(1);
    std::vector<std::thread> pool;
    for (int w = 0; w < t; ++w)
      pool.emplace_back([&, w] {
        for (int k = w; k < n; k += t) run(k);
      });
    for (auto& th : pool) th.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// The whole gripper's equations at a state: the bodies' residual G and condensed tangent H
/// (loads included), each FEM hinge's linearisation and kinematics.
template <int Dim>
struct WholeTangent {
  Eigen::VectorXd G;
  Eigen::MatrixXd H;
  std::vector<typename fem::CondensedHinge<Dim>::Linearisation> hinges;
  std::vector<HingePose> poses;
  double interior = 0.0;  ///< the largest hinge interior residual (relative)
};

/// What the FEM hinges of a mechanism share: which hinges, their kinematics and their assembly.
template <int Dim>
struct Whole {
  const Mechanism& m;
  const Mechanism& springs;
  const std::vector<int>& indices;
  std::vector<fem::CondensedHinge<Dim>>& fem;
  int threads;
  const PathFriction* path = nullptr;  ///< an increment of a loading path: its friction from the history

  [[nodiscard]] int count() const { return static_cast<int>(fem.size()); }
  [[nodiscard]] const Hinge& hinge(int k) const { return m.hinges[static_cast<std::size_t>(indices[static_cast<std::size_t>(k)])]; }
  [[nodiscard]] fem::CondensedHinge<Dim>& at(int k) const { return fem[static_cast<std::size_t>(k)]; }
  [[nodiscard]] HingePose kinematics(int k, const Eigen::VectorXd& q) const {
    const Hinge& h = hinge(k);
    return HingePose::at(h, m.bodies[static_cast<std::size_t>(h.body_a)].origin, m.bodies[static_cast<std::size_t>(h.body_b)].origin,
                         pair_state(h, q));
  }
  /// p = S (d − neutral_offset, t)
  [[nodiscard]] Eigen::Vector3d pose_of(int k, const HingePose& p) const {
    const Hinge& h = hinge(k);
    const Eigen::Vector3d w(p.w(0) - h.neutral_offset.x(), p.w(1) - h.neutral_offset.y(), p.w(2));
    return frame_signs(h).cwiseProduct(w);
  }
  /// The pose step Δp of hinge k for a step dq of the bodies.
  [[nodiscard]] Eigen::Vector3d pose_step(int k, const HingePose& p, const Eigen::VectorXd& dq) const {
    return frame_signs(hinge(k)).cwiseProduct(p.J * pair_state(hinge(k), dq));
  }

  [[nodiscard]] WholeTangent<Dim> tangent(const Eigen::VectorXd& q, const blm::ParamVector& x, const blm::InputVector& u,
                                          const std::vector<BodyLoad>& loads) const {
    WholeTangent<Dim> t;
    t.hinges.resize(static_cast<std::size_t>(count()));
    // a hinge whose tangent is not positive definite at its state (an interior moved by a long
    // step's linearisation) is first brought to equilibrium at its pose
    for_each_hinge(count(), threads, [&](int k) {
      try {
        t.hinges[static_cast<std::size_t>(k)] = at(k).linearise();
      } catch (const std::runtime_error&) {
        const fem::SolveResult r = at(k).relax();
        if (!r.converged)
          throw std::runtime_error(fmt::format("hinge \"{}\": its FEM has no equilibrium at its pose: {}", hinge(k).name, r.message));
        try {
          t.hinges[static_cast<std::size_t>(k)] = at(k).linearise();
        } catch (const std::runtime_error&) {
          const Eigen::Vector3d p = at(k).pose();
          throw std::runtime_error(
              fmt::format("hinge \"{}\": its FEM is unstable at its pose ({:.4f} mm, {:.4f} mm, {:.3f}°): the tangent stays indefinite at "
                          "equilibrium (a leaf buckles)",
                          hinge(k).name, 1e3 * p(0), 1e3 * p(1), p(2) * 180.0 / 3.141592653589793));
        }
      }
    });
    // the rest of the mechanism; with friction its (non-symmetric) forces too
    if (path)
      increment_residual(springs, q, x, u, *path->mu, *path->history, t.G, &t.H);
    else if (springs.friction > 0.0)
      equilibrium_residual(springs, q, x, u, t.G, &t.H);
    else
      energy_derivatives(springs, q, x, u, t.G, &t.H);
    for (const BodyLoad& l : loads) {
      const int d = first_dof(l.body);
      if (d < 0) continue;
      t.G.template segment<2>(d) -= l.force;
      t.G(d + 2) -= l.moment;
    }
    for (int k = 0; k < count(); ++k) {
      const auto& L = t.hinges[static_cast<std::size_t>(k)];
      const Hinge& h = hinge(k);
      const Eigen::Vector3d s = frame_signs(h);
      const HingePose p = kinematics(k, q);
      t.poses.push_back(p);
      const Vector6d g6 = p.J.transpose() * s.cwiseProduct(L.residual);
      Matrix6d H6 = p.J.transpose() * (s.asDiagonal() * L.stiffness * s.asDiagonal()) * p.J;
      p.add_curvature(s.cwiseProduct(L.force), H6);
      const int da = first_dof(h.body_a), db = first_dof(h.body_b);
      const int idx[6] = {da, da < 0 ? -1 : da + 1, da < 0 ? -1 : da + 2, db, db < 0 ? -1 : db + 1, db < 0 ? -1 : db + 2};
      for (int i = 0; i < 6; ++i) {
        if (idx[i] < 0) continue;
        t.G(idx[i]) += g6(i);
        for (int j = 0; j < 6; ++j)
          if (idx[j] >= 0) t.H(idx[i], idx[j]) += H6(i, j);
      }
      t.interior = std::max(t.interior, L.interior_residual);
    }
    return t;
  }

  /// The readings of the sensors on FEM hinges at bodies' state q, each hinge at `states` with
  /// block force `forces` (design frame): a link force from the block force, a gauge (2-D) from
  /// the strain field. Written into `readings` (the mechanism's sensor order).
  void read_sensors(const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& forces, const std::vector<Eigen::VectorXd>& states,
                    Eigen::VectorXd& readings) const {
    for (int k = 0; k < count(); ++k) {
      const int index = indices[static_cast<std::size_t>(k)];
      const Hinge& h = hinge(k);
      const HingePose p = kinematics(k, q);
      const Eigen::Vector3d F = frame_signs(h).cwiseProduct(forces[static_cast<std::size_t>(k)]);  // ∂W/∂w
      const Eigen::Vector2d on_b = -(p.ex * F(0) + p.ey * F(1));
      for (std::size_t i = 0; i < m.sensors.size(); ++i) {
        const Sensor& sensor = m.sensors[i];
        if (sensor.index != index) continue;
        const auto row = static_cast<Eigen::Index>(i);
        if (sensor.kind == SensorKind::link_force) {
          const Eigen::Vector2d f = sensor.link_body == h.body_b ? on_b : Eigen::Vector2d(-on_b);
          const Eigen::Vector2d axis = body_point(m, q, sensor.link_body, h.point) - body_point(m, q, sensor.link_body, sensor.other_end);
          readings(row) = f.dot(axis) / axis.norm();
        } else if (sensor.kind == SensorKind::strain_gauge) {
          if constexpr (Dim == 2)
            readings(row) = fem::gauge_strain(at(k).mesh(), at(k).displacements(states[static_cast<std::size_t>(k)]), at(k).geometry(),
                                              h.mirrored ? sensor.gauge.mirrored() : sensor.gauge);
        }
      }
    }
  }
};

}  // namespace

template <int Dim>
ContinuumGripper<Dim>::ContinuumGripper(const Mechanism& m, const std::vector<ContinuumHingeDesign>& designs,
                                        std::shared_ptr<const fem::MaterialLaw> law, ContinuumOptions options)
    : m_(m), springs_(m), options_(std::move(options)) {
  if (options_.threads <= 0) options_.threads = fem::default_solve_threads();
  springs_.hinges.clear();
  for (std::size_t i = 0; i < m.hinges.size(); ++i) {
    const Hinge& h = m.hinges[i];
    const auto d = std::find_if(designs.begin(), designs.end(), [&](const auto& x) { return x.geometry.id == h.model.id; });
    if (d == designs.end()) {
      springs_.hinges.push_back(h);
      continue;
    }
    const Eigen::Vector3d s = frame_signs(h);
    const Eigen::Vector2d reference(s(0) * h.neutral_offset.x(), h.neutral_offset.y());
    indices_.push_back(static_cast<int>(i));
    hinges_.emplace_back(d->geometry, law, options_.analysis, reference, d->modulus_scale);
  }
}

template <int Dim>
ContinuumGripper<Dim>::ContinuumGripper(ContinuumGripper&&) noexcept = default;
template <int Dim>
ContinuumGripper<Dim>::~ContinuumGripper() = default;

template <int Dim>
ContinuumEquilibrium ContinuumGripper<Dim>::solve(const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd& start,
                                                  const std::vector<BodyLoad>& loads, bool cold_retry) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool warm = warm_ && options_.warm_start;
  ContinuumEquilibrium e = solve_once(x, u, start, loads, warm);
  if (!e.equilibrium.converged && warm && cold_retry) e = solve_once(x, u, start, loads, false);
  warm_ = e.equilibrium.converged;
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

template <int Dim>
ContinuumEquilibrium ContinuumGripper<Dim>::solve_increment(const blm::ParamVector& x, const blm::InputVector& u,
                                                            const Eigen::VectorXd& from, const std::vector<double>& mu,
                                                            FrictionHistory& history) {
  struct Reset {
    std::optional<PathFriction>& path;
    ~Reset() { path.reset(); }
  } reset{path_};
  path_ = PathFriction{&mu, &history};
  ContinuumEquilibrium e = solve(x, u, from, {}, false);
  if (e.equilibrium.converged) accept_increment(springs_, e.equilibrium.q, x, u, mu, history);
  return e;
}

template <int Dim>
ContinuumEquilibrium ContinuumGripper<Dim>::solve_once(const blm::ParamVector& x, const blm::InputVector& u, const Eigen::VectorXd& start,
                                                       const std::vector<BodyLoad>& loads, bool warm) {
  const auto t0 = std::chrono::steady_clock::now();
  // a path increment without friction anywhere is the frictionless gripper's (energy) solve
  const bool friction =
      springs_.friction > 0.0 || (path_ && std::any_of(path_->mu->begin(), path_->mu->end(), [](double mu) { return mu > 0.0; }));
  const Whole<Dim> whole{m_, springs_, indices_, hinges_, options_.threads, path_ ? &*path_ : nullptr};
  const int nq = m_.unknowns();
  const int nh = whole.count();
  ContinuumEquilibrium out;
  Equilibrium& e = out.equilibrium;
  Eigen::VectorXd q = start.size() == nq ? start : Eigen::VectorXd::Zero(nq);
  for (int k = 0; k < nh; ++k) out.hinge_dofs += whole.at(k).dofs();

  const auto load_energy = [&](const Eigen::VectorXd& state) {
    double w = 0.0;
    for (const BodyLoad& l : loads) {
      const int d = first_dof(l.body);
      if (d >= 0) w += l.force.dot(state.segment<2>(d)) + l.moment * state(d + 2);
    }
    return w;
  };
  double load_scale = u.size() ? u.cwiseAbs().maxCoeff() : 0.0;  // as the PRBM's solve, with the body loads
  for (const BodyLoad& l : loads) load_scale = std::max({load_scale, l.force.cwiseAbs().maxCoeff(), std::abs(l.moment)});
  const double tol = options_.tolerance * std::max(1.0, load_scale);
  std::vector<Eigen::Vector3d> forces(static_cast<std::size_t>(nh), Eigen::Vector3d::Zero());  // each hinge's ∂W/∂p, last linearised
  const auto finish = [&](bool converged, std::string message) {
    const int iterations = e.iterations;
    const double last_residual = e.residual;
    e = evaluate_state(m_, q, x, u);
    e.iterations = iterations;
    e.residual = last_residual;
    e.converged = converged;
    e.message = std::move(message);
    std::vector<Eigen::VectorXd> states;
    for (int k = 0; k < nh; ++k) {
      auto& fh = whole.at(k);
      out.hinges.push_back(whole.hinge(k).name);
      out.poses.push_back(fh.pose());
      out.forces.push_back(forces[static_cast<std::size_t>(k)]);
      out.energies.push_back(fh.energy(fh.state()));
      states.push_back(fh.state());
    }
    whole.read_sensors(q, forces, states, e.sensor_readings);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };

  // each hinge's FEM at its pose in the start state: placed from the unloaded hinge, or (warm)
  // moved there from its last state by its linearised response
  std::vector<std::string> failed(static_cast<std::size_t>(nh));
  for_each_hinge(nh, options_.threads, [&](int k) {
    auto& fh = whole.at(k);
    const Eigen::Vector3d target = whole.pose_of(k, whole.kinematics(k, q));
    if (warm) {
      try {
        const auto l = fh.linearise();
        fh.accept(fh.trial(l, target - fh.pose(), 1.0, target));
      } catch (const std::exception& ex) {
        failed[static_cast<std::size_t>(k)] = ex.what();
      }
      return;
    }
    const fem::SolveResult r = fh.place(target);
    if (!r.converged) failed[static_cast<std::size_t>(k)] = r.message;
  });
  for (int k = 0; k < nh; ++k)
    if (!failed[static_cast<std::size_t>(k)].empty()) {
      ++out.placement_failures;
      return finish(false, fmt::format("hinge \"{}\": its FEM could not be placed at the start pose: {}", whole.hinge(k).name,
                                       failed[static_cast<std::size_t>(k)]));
    }

  const auto total_energy = [&](const Eigen::VectorXd& state, const std::vector<Eigen::VectorXd>& hinge_states) {
    double w = potential_energy(springs_, state, x, u) - load_energy(state);
    for (int k = 0; k < nh; ++k) w += whole.at(k).energy(hinge_states[static_cast<std::size_t>(k)]);
    return w;
  };
  std::vector<Eigen::VectorXd> states(static_cast<std::size_t>(nh));
  for (int k = 0; k < nh; ++k) states[static_cast<std::size_t>(k)] = whole.at(k).state();
  double energy = total_energy(q, states);
  double residual = std::numeric_limits<double>::infinity(), interior = 0.0;
  std::optional<WholeTangent<Dim>> accepted_tangent;  // the friction line search's, at the state it accepted
  for (int it = 0; it < options_.max_iterations; ++it) {
    WholeTangent<Dim> t;
    try {
      if (accepted_tangent) {
        t = std::move(*accepted_tangent);
        accepted_tangent.reset();
      } else {
        t = whole.tangent(q, x, u, loads);
      }
    } catch (const std::exception& ex) {
      return finish(false, fmt::format("after {} iterations (‖R‖ = {:.3g} N): a hinge's tangent failed: {}", it, residual, ex.what()));
    }
    for (int k = 0; k < nh; ++k) forces[static_cast<std::size_t>(k)] = t.hinges[static_cast<std::size_t>(k)].force;
    residual = t.G.norm();
    interior = t.interior;
    e.iterations = it;
    e.residual = residual;
    if (!std::isfinite(residual)) return finish(false, fmt::format("after {} iterations the residual is not finite", it));
    if (residual <= tol && interior <= options_.interior_tolerance) return finish(true, "");

    Eigen::VectorXd dq;
    if (friction) {
      // friction's forces are no gradient: an LU step, and the line search on ‖R‖ below
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(t.H);
      if (!(lu.rcond() > 1e-14))
        return finish(false, fmt::format("after {} iterations (‖R‖ = {:.3g} N): the whole gripper's tangent is singular", it, residual));
      dq = lu.solve(-t.G);
    } else {
      Eigen::LLT<Eigen::MatrixXd> llt(t.H);
      const double mean = t.H.diagonal().cwiseAbs().mean();
      for (double shift = 1e-10 * mean; llt.info() != Eigen::Success; shift *= 10.0) {
        if (shift > mean)
          return finish(false, fmt::format("after {} iterations (‖R‖ = {:.3g} N): the whole gripper's tangent is not positive definite", it,
                                           residual));
        llt.compute(t.H + shift * Eigen::MatrixXd::Identity(nq, nq));
      }
      dq = llt.solve(-t.G);
    }
    std::vector<Eigen::Vector3d> steps;
    for (int k = 0; k < nh; ++k) steps.push_back(whole.pose_step(k, t.poses[static_cast<std::size_t>(k)], dq));
    const double slope = t.G.dot(dq);
    bool accepted = false;
    if (friction) {
      // backtracking on the residual: each trial's hinges take their trial states and are
      // linearised there (restored when the trial is refused)
      for (double alpha = 1.0; alpha > 1e-6 && !accepted; alpha *= 0.5) {
        const Eigen::VectorXd qt = q + alpha * dq;
        std::vector<Eigen::VectorXd> saved(static_cast<std::size_t>(nh));
        for (int k = 0; k < nh; ++k) {
          saved[static_cast<std::size_t>(k)] = whole.at(k).state();
          whole.at(k).accept(whole.at(k).trial(t.hinges[static_cast<std::size_t>(k)], steps[static_cast<std::size_t>(k)], alpha,
                                               whole.pose_of(k, whole.kinematics(k, qt))));
        }
        double rt = std::numeric_limits<double>::infinity();
        std::optional<WholeTangent<Dim>> tt;
        try {
          tt = whole.tangent(qt, x, u, loads);
          rt = tt->G.norm();
        } catch (const std::exception&) {
        }
        if (std::isfinite(rt) && rt <= (1.0 - 1e-4 * alpha) * residual) {
          q = qt;
          accepted = true;
          accepted_tangent = std::move(tt);
        } else {
          for (int k = 0; k < nh; ++k) whole.at(k).accept(std::move(saved[static_cast<std::size_t>(k)]));
        }
      }
    }
    for (double alpha = 1.0; alpha > 1e-6 && !friction; alpha *= 0.5) {
      const Eigen::VectorXd qt = q + alpha * dq;
      std::vector<Eigen::VectorXd> trial(static_cast<std::size_t>(nh));
      for (int k = 0; k < nh; ++k)
        trial[static_cast<std::size_t>(k)] = whole.at(k).trial(t.hinges[static_cast<std::size_t>(k)], steps[static_cast<std::size_t>(k)],
                                                               alpha, whole.pose_of(k, whole.kinematics(k, qt)));
      const double et = total_energy(qt, trial);
      if (std::isfinite(et) && (et <= energy + 1e-4 * alpha * slope || std::abs(et - energy) <= 1e-13 * std::max(1.0, std::abs(energy)))) {
        q = qt;
        energy = et;
        for (int k = 0; k < nh; ++k) whole.at(k).accept(std::move(trial[static_cast<std::size_t>(k)]));
        accepted = true;
        break;
      }
    }
    if (!accepted)
      return finish(false, fmt::format("after {} iterations (‖R‖ = {:.3g} N, hinge interiors {:.2g}): the line search found no descent", it,
                                       residual, interior));
  }
  return finish(false, fmt::format("{} iterations did not converge (‖R‖ = {:.3g} N, tolerance {:.3g} N; hinge interiors {:.2g})",
                                   options_.max_iterations, residual, tol, interior));
}

template <int Dim>
blm::BlmModel ContinuumGripper<Dim>::linearise(const blm::ParamVector& x_bar, const blm::InputVector& u_bar, const ContinuumEquilibrium& at,
                                               const std::string& name, double actuator_step) {
  if (!at.equilibrium.converged) throw NoConvergence("continuum BLM: the equilibrium did not converge: " + at.equilibrium.message);
  if (m_.friction > 0.0)
    throw InputError("continuum BLM: friction is on; the BLM is regenerated from the frictionless gripper (docs/gripper-model.md)");
  const Whole<Dim> whole{m_, springs_, indices_, hinges_, options_.threads, nullptr};
  const int nq = m_.unknowns(), nx = m_.param_count(), nu = m_.input_count(), nc = static_cast<int>(m_.contacts.size());
  const int ns = static_cast<int>(m_.sensors.size()), nh = whole.count();
  // the first order at a converged state: J_f, L_f, J_z
  const auto first_order = [&](const Eigen::VectorXd& q, const blm::InputVector& u, blm::BlmModel& b) {
    const WholeTangent<Dim> t = whole.tangent(q, x_bar, u, {});
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(t.H);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-14 * ldlt.vectorD().cwiseAbs().maxCoeff()))
      throw InputError("continuum BLM: the whole gripper's tangent is singular at this equilibrium (an unconstrained motion)");
    Eigen::MatrixXd V(nq + nx + nu, nx + nu);  // directions in all variables, [dq/dp; I]
    V.topRows(nq) = -ldlt.solve(parameter_hessian(springs_, q, x_bar, u));
    V.bottomRows(nx + nu).setIdentity();
    Eigen::VectorXd values;
    Eigen::MatrixXd grad;
    output_derivatives(m_, q, x_bar, u, values, grad);
    Eigen::MatrixXd dy = grad * V;
    // the sensors on FEM hinges: their readings and, by central differences along each
    // direction with the hinges' forces and fields following their linearisation, their rates
    std::vector<Eigen::Vector3d> forces;
    std::vector<Eigen::VectorXd> states;
    for (int k = 0; k < nh; ++k) {
      forces.push_back(t.hinges[static_cast<std::size_t>(k)].force);
      states.push_back(whole.at(k).state());
    }
    Eigen::VectorXd readings = values.tail(ns);
    whole.read_sensors(q, forces, states, readings);
    const bool fem_sensors = std::any_of(m_.sensors.begin(), m_.sensors.end(), [&](const Sensor& s) {
      return (s.kind == SensorKind::link_force || s.kind == SensorKind::strain_gauge) &&
             std::find(indices_.begin(), indices_.end(), s.index) != indices_.end();
    });
    if (fem_sensors)
      for (int j = 0; j < nx + nu; ++j) {
        const Eigen::VectorXd dq = V.col(j).head(nq);
        const double scale = dq.cwiseAbs().maxCoeff();
        if (scale == 0.0) continue;
        const double h = 1e-7 / scale;  // body motions of 0.1 µm (or µrad)
        Eigen::VectorXd plus = readings, minus = readings;
        for (const double sign : {1.0, -1.0}) {
          std::vector<Eigen::Vector3d> f = forces;
          std::vector<Eigen::VectorXd> st = states;
          for (int k = 0; k < nh; ++k) {
            const auto& L = t.hinges[static_cast<std::size_t>(k)];
            const Eigen::Vector3d dp = sign * h * whole.pose_step(k, t.poses[static_cast<std::size_t>(k)], dq);
            f[static_cast<std::size_t>(k)] += L.stiffness * dp;
            st[static_cast<std::size_t>(k)] = whole.at(k).response_to(L, dp);
          }
          whole.read_sensors(q + sign * h * dq, f, st, sign > 0 ? plus : minus);
        }
        for (int r = 0; r < ns; ++r) {
          const Sensor& s = m_.sensors[static_cast<std::size_t>(r)];
          if ((s.kind == SensorKind::link_force || s.kind == SensorKind::strain_gauge) &&
              std::find(indices_.begin(), indices_.end(), s.index) != indices_.end())
            dy(nc + r, j) = (plus(r) - minus(r)) / (2 * h);
        }
      }
    b.x_bar = x_bar;
    b.u_bar = u;
    b.f_bar = values.head(nc);
    b.s_bar = readings;
    b.J_f = dy.topLeftCorner(nc, nx);
    b.L_f = dy.block(0, nx, nc, nu);
    b.J_z = dy.bottomLeftCorner(ns, nx);
  };

  blm::BlmModel b;
  b.name = name;
  first_order(at.equilibrium.q, u_bar, b);
  b.u_bar = u_bar;
  label_blm(m_, b);

  // H_f = ∂J_f/∂f_a: J_f at f_a ± δ, each from a re-solve started at `at`
  std::vector<Eigen::VectorXd> saved;
  for (int k = 0; k < nh; ++k) saved.push_back(whole.at(k).state());
  Eigen::MatrixXd J[2];
  for (int side = 0; side < 2; ++side) {
    blm::InputVector u = u_bar;
    u(actuator_input) += (side == 0 ? 1.0 : -1.0) * actuator_step;
    for (int k = 0; k < nh; ++k) whole.at(k).accept(saved[static_cast<std::size_t>(k)]);
    const ContinuumEquilibrium e = solve(x_bar, u, at.equilibrium.q);
    if (!e.equilibrium.converged)
      throw NoConvergence(fmt::format("continuum BLM: the re-solve at f_a = {:g} N for H_f: {}", u(actuator_input), e.equilibrium.message));
    blm::BlmModel side_model;
    first_order(e.equilibrium.q, u, side_model);
    J[side] = side_model.J_f;
  }
  for (int k = 0; k < nh; ++k) whole.at(k).accept(saved[static_cast<std::size_t>(k)]);
  b.H_f = (J[0] - J[1]) / (2 * actuator_step);
  return b;
}

template <int Dim>
Eigen::VectorXd ContinuumGripper<Dim>::unloaded_state(const Eigen::VectorXd& start) const {
  const int nq = m_.unknowns(), nh = static_cast<int>(indices_.size());
  Eigen::VectorXd q = start.size() == nq ? start : Eigen::VectorXd::Zero(nq);
  const auto pose = [&](int k, const Eigen::VectorXd& state, Eigen::Matrix<double, 3, Eigen::Dynamic>* J) {
    const Hinge& h = m_.hinges[static_cast<std::size_t>(indices_[static_cast<std::size_t>(k)])];
    const HingePose p = HingePose::at(h, m_.bodies[static_cast<std::size_t>(h.body_a)].origin,
                                      m_.bodies[static_cast<std::size_t>(h.body_b)].origin, pair_state(h, state));
    if (J) {
      J->setZero(3, nq);
      const Eigen::Matrix<double, 3, 6> Jp = frame_signs(h).asDiagonal() * p.J;
      if (h.body_a != 0) J->middleCols<3>(first_dof(h.body_a)) = Jp.leftCols<3>();
      if (h.body_b != 0) J->middleCols<3>(first_dof(h.body_b)) = Jp.rightCols<3>();
    }
    const Eigen::Vector3d w(p.w(0) - h.neutral_offset.x(), p.w(1) - h.neutral_offset.y(), p.w(2));
    return Eigen::Vector3d(frame_signs(h).cwiseProduct(w));
  };
  double norm = 0.0;
  for (int it = 0; it < 50; ++it) {
    Eigen::VectorXd r(3 * nh);
    Eigen::MatrixXd J(3 * nh, nq);
    for (int k = 0; k < nh; ++k) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jk;
      r.segment<3>(3 * k) = pose(k, q, &Jk);
      J.middleRows<3>(3 * k) = Jk;
    }
    norm = r.cwiseAbs().maxCoeff();
    if (norm <= 1e-13) break;
    // the least-squares step of least norm: bodies no FEM hinge moves (the object) keep their poses
    q += J.completeOrthogonalDecomposition().solve(-r);
  }
  if (!(norm <= 1e-10))
    throw InputError("mechanism.hinges", fmt::format("neutral angles and offsets {:.3g} apart", norm),
                     "expected a pose of the bodies at which every TFCH hinge is at its neutral angle and offset (the unloaded "
                     "gripper, stress-free)");
  return q;
}

template class ContinuumGripper<2>;
template class ContinuumGripper<3>;

}  // namespace flexgrip::reduction
