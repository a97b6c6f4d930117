#include "reduction/viscoelastic_hinge.hpp"
#include "errors/errors.hpp"

#include "reduction/ida_solver.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace flexgrip::reduction {

namespace {

/// y = (θ, m_1..m_n). Relaxation: θ is prescribed (θ − θ0 = 0); creep: K∞θ + Σm = M0.
struct Problem {
  double k_inf;
  std::vector<double> k, tau;
  bool creep;
  double load;  // θ0 or M0
};

int residual(sunrealtype, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  const sunrealtype* y = N_VGetArrayPointer(yy);
  const sunrealtype* d = N_VGetArrayPointer(yp);
  sunrealtype* r = N_VGetArrayPointer(rr);
  const std::size_t n = p.k.size();
  if (p.creep) {
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i) m += y[1 + i];
    r[0] = p.k_inf * y[0] + m - p.load;
  } else {
    r[0] = y[0] - p.load;
  }
  for (std::size_t i = 0; i < n; ++i) r[1 + i] = d[1 + i] + y[1 + i] / p.tau[i] - p.k[i] * d[0];
  return 0;
}

TimeCurve integrate(const Problem& p, const std::vector<double>& times, const TimeIntegration& o) {
  for (std::size_t k = 0; k < times.size(); ++k)
    if (!(times[k] > 0.0) || (k > 0 && !(times[k] > times[k - 1])))
      throw flexgrip::InputError("times: the output times must be > 0 s and increasing");
  const int n = static_cast<int>(p.k.size() + 1);
  // consistent initial values at t = 0⁺: the glassy response, then the rates that keep F = 0
  Eigen::VectorXd y0(n), yp0(n);
  double k0 = p.k_inf;
  for (double ki : p.k) k0 += ki;
  const double theta0 = p.creep ? p.load / k0 : p.load;
  y0(0) = theta0;
  double relax = 0.0;
  for (std::size_t i = 0; i < p.k.size(); ++i) {
    y0(static_cast<Eigen::Index>(1 + i)) = p.k[i] * theta0;
    relax += p.k[i] * theta0 / p.tau[i];
  }
  yp0(0) = p.creep ? relax / k0 : 0.0;
  for (std::size_t i = 0; i < p.k.size(); ++i)
    yp0(static_cast<Eigen::Index>(1 + i)) = p.k[i] * yp0(0) - y0(static_cast<Eigen::Index>(1 + i)) / p.tau[i];
  detail::IdaSolver ida(n, residual, nullptr, const_cast<Problem*>(&p), y0, yp0, o.relative_tolerance,
                        o.absolute_tolerance * std::max(1.0, std::abs(p.load)), 100000);
  TimeCurve c;
  for (double t : times) {
    ida.advance(t);
    const auto y = ida.y();
    c.times.push_back(t);
    if (p.creep) {
      c.values.push_back(y(0));
    } else {
      double m = p.k_inf * y(0);
      for (std::size_t i = 0; i < p.k.size(); ++i) m += y(static_cast<Eigen::Index>(1 + i));
      c.values.push_back(m);
    }
  }
  c.steps = ida.steps();
  c.residual_evaluations = ida.residual_evaluations();
  return c;
}

Problem make(double k0, const fem::PronySeries& s, bool creep, double load) {
  s.validate("creep.prony");
  if (!(k0 > 0.0)) throw flexgrip::InputError("hinge stiffness: must be > 0 N·m/rad");
  Problem p{k0 * s.long_term(), {}, s.times, creep, load};
  for (double g : s.weights) p.k.push_back(g * k0);
  return p;
}

}  // namespace

TimeCurve hinge_relaxation(double k0, const fem::PronySeries& s, double angle, const std::vector<double>& times, const TimeIntegration& o) {
  return integrate(make(k0, s, false, angle), times, o);
}

TimeCurve hinge_creep(double k0, const fem::PronySeries& s, double moment, const std::vector<double>& times, const TimeIntegration& o) {
  return integrate(make(k0, s, true, moment), times, o);
}

std::vector<ViscoelasticSpring> fem_viscoelastic_springs(const std::vector<mesh::HingeGeometry>& hinges,
                                                         std::shared_ptr<const fem::MaterialLaw> law, const fem::PronySeries& material,
                                                         const ViscoelasticSpringOptions& o) {
  const int decades = static_cast<int>(std::lround(std::log10(o.last_time / o.first_time)));
  const auto times = log_times(o.first_time, o.last_time, decades * o.points_per_decade + 1);
  std::vector<ViscoelasticSpring> out;
  for (const auto& h : hinges) {
    const auto r = fem::hinge_time_response<2>(h, law, material, fem::HeldQuantity::angle, o.angle, times, o.fem);
    if (!r.converged) throw flexgrip::NoConvergence(r.message);
    ViscoelasticSpring s;
    s.id = h.id;
    s.fem_instantaneous = r.instantaneous_moment / r.instantaneous_angle;
    s.fem_times = r.times;
    for (std::size_t k = 0; k < r.times.size(); ++k) s.fem_stiffness.push_back(r.moments[k] / r.angles[k]);
    s.time_steps = r.time_steps;
    const fem::PronyFit f = fem::fit_relaxation(s.fem_times, s.fem_stiffness, o.terms_per_decade);
    s.k0 = f.instantaneous;
    s.series = f.series;
    s.rms_residual = f.rms_residual;
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<double> log_times(double t0, double t1, int n) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(t0 * std::pow(t1 / t0, n > 1 ? static_cast<double>(k) / (n - 1) : 0.0));
  return t;
}

}  // namespace flexgrip::reduction
