#include "fem/hinge_viscoelastic.hpp"
#include "errors/errors.hpp"

#include "fem/material/viscoelastic.hpp"
#include "fem/rigid_block_problem.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexgrip::fem {

template <int Dim>
HingeTimeResponse hinge_time_response(const mesh::HingeGeometry& hinge, std::shared_ptr<const MaterialLaw> law, const PronySeries& series,
                                      HeldQuantity held, double value, const std::vector<double>& times,
                                      const ViscoelasticHingeOptions& o) {
  hinge.validate();
  series.validate("creep");
  if (!std::isfinite(value) || value == 0.0)
    throw flexgrip::InputError(fmt::format("{}: {:g} is not valid; expected a finite, non-zero value",
                                           held == HeldQuantity::angle ? "held angle" : "held moment", value));
  for (std::size_t k = 0; k < times.size(); ++k)
    if (!(times[k] > 0.0) || !std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1])))
      throw flexgrip::InputError(fmt::format("times[{}]: {:g} s is not valid; expected increasing times > 0 s", k, times[k]));
  if (!(o.first_step > 0.0) || !(o.growth > 1.0) || !(o.rotation_tolerance > 0.0))
    throw flexgrip::InputError("viscoelastic options: first_step > 0, growth > 1 and rotation_tolerance > 0 are required");

  constexpr int rz = block_dofs<Dim> - 1;
  HingeTimeResponse r;
  r.id = hinge.id;
  r.held = held;
  const auto m = hinge_mesh<Dim>(hinge, o.analysis);
  HyperelasticBody<Dim> body(m, law, o.analysis.mode);
  Boundary<Dim> bc = hinge_boundary<Dim>(m, o.analysis.support, value, 0.0);
  if (held == HeldQuantity::moment) {
    bc.blocks[0].prescribed[rz].reset();
    bc.blocks[0].load[rz] = value;
  }
  const RigidBlockProblem<Dim> problem(body, m, bc);
  r.dofs = problem.size();
  // the steps are judged by rotation changes of order rotation_tolerance: solve well below it
  NewtonOptions newton = o.analysis.newton;
  newton.relative_tolerance = std::min(newton.relative_tolerance, 1e-4 * o.rotation_tolerance);
  NewtonSolver solver(newton, o.analysis.steps);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(problem.size());

  // t = 0⁺: the instantaneous (elastic) response, loaded in steps of the load factor
  SolveResult s = solver.solve(problem, q, 0.0, 1.0);
  if (!s.converged) {
    r.converged = false;
    r.message = fmt::format("hinge {}: the instantaneous load stopped at load factor {:.3g}: {}", hinge.id, s.load_reached, s.message);
    r.newton_iterations = solver.stats().newton_iterations;
    return r;
  }
  auto state = [&](const Eigen::VectorXd& at) {
    const BlockReaction<Dim> b = problem.block(0, at, 1.0);
    return std::pair{b.displacement(rz), b.force(rz)};
  };
  std::tie(r.instantaneous_angle, r.instantaneous_moment) = state(q);
  r.instantaneous_displacement = problem.displacements(q, 1.0);
  PronyHistory<Dim> history(series, body.point_count());
  history.commit(0.0, body.base_second_piola(problem.displacements(q, 1.0)));

  double t = 0.0, dt = o.first_step, angle = r.instantaneous_angle;
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(q.size());  // dq/dt of the last step: the predictor
  for (double target : times) {
    while (t < target) {
      const bool last = t + dt >= target * (1.0 - 1e-12);
      const double step = last ? target - t : dt;
      body.set_viscous_terms(history.step_terms(step));
      Eigen::VectorXd trial = q + step * rate;
      const double predicted = state(trial).first;
      s = solver.solve(problem, trial, 1.0, 1.0);
      const double new_angle = s.converged ? state(trial).first : angle;
      // local error estimate: the corrector's departure from the linear predictor, O(Δt²)
      const double error = std::abs(new_angle - predicted) / std::max(std::abs(angle), 1e-12);
      if (!s.converged || error > o.rotation_tolerance) {
        ++r.rejected_steps;
        dt = 0.5 * step;
        if (dt < o.min_step) {
          r.converged = false;
          r.time_reached = t;
          r.message = fmt::format("hinge {}: time steps cut below {:g} s at t = {:g} s", hinge.id, o.min_step, t);
          r.newton_iterations = solver.stats().newton_iterations;
          body.set_viscous_terms({});
          return r;
        }
        continue;
      }
      ++r.time_steps;
      rate = (trial - q) / step;
      q = trial;
      t = last ? target : t + step;
      angle = new_angle;
      history.commit(step, body.base_second_piola(problem.displacements(q, 1.0)));
      // next step from the error estimate (∝ Δt²), at most `growth` times longer
      const double factor = error > 0.0 ? 0.9 * std::sqrt(o.rotation_tolerance / error) : o.growth;
      dt = std::max(dt, step) * std::clamp(factor, 0.5, o.growth);
    }
    const auto [a, moment] = state(q);
    r.times.push_back(target);
    r.angles.push_back(a);
    r.moments.push_back(moment);
    r.displacements.push_back(problem.displacements(q, 1.0));
  }
  r.time_reached = t;
  r.newton_iterations = solver.stats().newton_iterations;
  body.set_viscous_terms({});
  return r;
}

template HingeTimeResponse hinge_time_response<2>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, const PronySeries&,
                                                  HeldQuantity, double, const std::vector<double>&, const ViscoelasticHingeOptions&);
template HingeTimeResponse hinge_time_response<3>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, const PronySeries&,
                                                  HeldQuantity, double, const std::vector<double>&, const ViscoelasticHingeOptions&);

}  // namespace flexgrip::fem
