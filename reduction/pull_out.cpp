#include "reduction/pull_out.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace flexgrip::reduction {

double palm_release_force(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& start, double limit,
                          double tolerance) {
  constexpr int palm = 4;
  // follow the pull-out force up in steps (each solve warm-started from the last), then bisect
  Equilibrium last = start;
  double at = 0.0;
  auto solve_at = [&](double fy, const Equilibrium& from, double from_fy) {
    blm::InputVector v = u, w = u;
    v(1) = fy;
    w(1) = from_fy;
    return solve_equilibrium(m, x, v, &from, &x, &w);
  };
  {
    const Equilibrium e = solve_at(0.0, start, u(1));
    if (!e.converged) return -1.0;
    if (!e.in_contact[palm]) return 0.0;
    last = e;
  }
  const double step = 0.25;
  while (at < limit) {
    const double next = std::min(limit, at + step);
    const Equilibrium e = solve_at(next, last, at);
    if (!e.converged) return -1.0;
    if (!e.in_contact[palm]) {
      double lo = at, hi = next;
      while (hi - lo > tolerance) {
        const double mid = 0.5 * (lo + hi);
        const Equilibrium b = solve_at(mid, last, at);
        if (!b.converged) return -1.0;
        (b.in_contact[palm] ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    last = e;
    at = next;
  }
  return limit;
}

PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const std::vector<double>& mu,
                                    const Equilibrium& start, const blm::InputVector& start_u, const PathPullOutOptions& o) {
  return palm_release_along_path(
      m, x, u, start, start_u,
      [&](const blm::InputVector& v, const Equilibrium& from, FrictionHistory& history) {
        return solve_increment(m, x, v, from, mu, history);
      },
      o);
}

PathPullOut palm_release_along_path(const Mechanism& m, const blm::ParamVector& x, const blm::InputVector& u, const Equilibrium& start,
                                    const blm::InputVector& start_u, const PathIncrement& increment, const PathPullOutOptions& o) {
  PathPullOut out;
  FrictionHistory history = stick_where_closed(m, x, start_u, start);
  Equilibrium last = start;
  blm::InputVector at = start_u;
  // one increment to `to`, halved (up to 6 times) when Newton fails across a stick–slip change
  auto advance = [&](const blm::InputVector& to) {
    blm::InputVector from = at;
    for (int halvings = 0;;) {
      const blm::InputVector target = halvings == 0 ? to : from + (to - from) * std::ldexp(1.0, -halvings);
      FrictionHistory trial = history;
      Equilibrium e = increment(target, last, trial);
      if (e.converged) {
        ++out.increments;
        history = std::move(trial);
        last = std::move(e);
        from = target;
        at = target;
        if (halvings == 0) return true;
        halvings = 0;  // go on to `to` from here
        continue;
      }
      if (++halvings > 6) {
        out.message = fmt::format("no equilibrium at f_a = {:.3f} N, f_e,y = {:.3f} N: {}", target(actuator_input), target(1), e.message);
        return false;
      }
    }
  };
  // close to f_a (at the start's pull-out force), then pull
  blm::InputVector u_close = start_u;
  const double fa = u(actuator_input);
  const int close_steps = std::max(1, static_cast<int>(std::ceil(std::abs(fa - start_u(actuator_input)) / o.actuator_step)));
  for (int k = 1; k <= close_steps; ++k) {
    u_close(actuator_input) = start_u(actuator_input) + (fa - start_u(actuator_input)) * k / close_steps;
    if (!advance(u_close)) return out;
  }
  blm::InputVector pull = u;
  pull(1) = at(1);
  if (!advance(pull)) return out;
  if (!last.in_contact[static_cast<std::size_t>(o.palm)]) {
    out.release = pull(1);
    out.converged = true;
    return out;
  }
  while (at(1) < o.limit) {
    blm::InputVector next = at;
    next(1) = std::min(o.limit, at(1) + o.pull_step);
    const FrictionHistory before = history;
    const Equilibrium held = last;
    const blm::InputVector held_u = at;
    if (!advance(next)) return out;
    if (!last.in_contact[static_cast<std::size_t>(o.palm)]) {
      double lo = held_u(1), hi = next(1);
      while (hi - lo > o.tolerance) {
        const double mid = 0.5 * (lo + hi);
        FrictionHistory trial = before;
        blm::InputVector v = held_u;
        v(1) = mid;
        const Equilibrium e = increment(v, held, trial);
        if (!e.converged) break;
        (e.in_contact[static_cast<std::size_t>(o.palm)] ? lo : hi) = mid;
      }
      out.release = 0.5 * (lo + hi);
      out.converged = true;
      return out;
    }
  }
  out.release = o.limit;
  out.converged = true;
  return out;
}

}  // namespace flexgrip::reduction
