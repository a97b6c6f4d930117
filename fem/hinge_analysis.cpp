#include "fem/hinge_analysis.hpp"
#include "errors/errors.hpp"

#include "fem/rigid_block_problem.hpp"
#include "fem/threads.hpp"
#include "mesh/tfch_profile.hpp"
#include "mesh/tfch_solid.hpp"

#include <fmt/format.h>
#include <Eigen/LU>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <thread>

namespace flexgrip::fem {

namespace {

template <int Dim>
constexpr int rotation_z = block_dofs<Dim> - 1;  // index of the rotation about the hinge axis

}  // namespace

template <int Dim>
Boundary<Dim> hinge_boundary(const typename HyperelasticBody<Dim>::Mesh& m, BlockSupport support, double angle, double axial) {
  Boundary<Dim> bc;
  for (int n : m.node_sets.at("fixed"))
    for (int c = 0; c < Dim; ++c) bc.clamped.emplace_back(n, c);
  RigidBlock<Dim> blk;
  blk.nodes = m.node_sets.at("moving");  // master at the crossing point, the origin
  blk.prescribed[static_cast<std::size_t>(rotation_z<Dim>)] = angle;
  if (support == BlockSupport::pinned)  // a revolute joint: every other block DOF held
    for (int k = 0; k < rotation_z<Dim>; ++k) blk.prescribed[static_cast<std::size_t>(k)] = 0.0;
  blk.load[1] = axial;
  bc.blocks.push_back(blk);
  return bc;
}

template <int Dim>
typename HyperelasticBody<Dim>::Mesh hinge_mesh(const mesh::HingeGeometry& h, const HingeAnalysisOptions& o) {
  if constexpr (Dim == 2)
    return mesh::mesh_tfch_profile(h, o.mesh);
  else
    return mesh::mesh_tfch_solid(h, o.mesh_3d);
}

template Boundary<2> hinge_boundary<2>(const mesh::TriMesh&, BlockSupport, double, double);
template Boundary<3> hinge_boundary<3>(const mesh::TetMesh&, BlockSupport, double, double);
template mesh::TriMesh hinge_mesh<2>(const mesh::HingeGeometry&, const HingeAnalysisOptions&);
template mesh::TetMesh hinge_mesh<3>(const mesh::HingeGeometry&, const HingeAnalysisOptions&);

namespace {

/// The block's rotational tangent stiffness: other block DOFs relaxed (free) or held (pinned).
double rotational_tangent(const Eigen::MatrixXd& K, BlockSupport support) {
  const Eigen::Index r = K.rows() - 1;
  if (support == BlockSupport::pinned) return K(r, r);
  return 1.0 / K.inverse()(r, r);
}

/// The moving block's condensed stiffness at states of problems on one body: the problem with
/// the block free is built once, and so is its symbolic factorisation.
template <int Dim>
class BlockStiffness {
 public:
  explicit BlockStiffness(const RigidBlockProblem<Dim>& base) : free_(base.with_free_block(0)), dofs_(free_.block_unknowns(0)) {}
  Eigen::MatrixXd operator()(const RigidBlockProblem<Dim>& p, const Eigen::VectorXd& q, double load) {
    const auto t0 = std::chrono::steady_clock::now();
    Eigen::MatrixXd K = condenser_.stiffness(free_, free_.unknowns_from(p, q, load), load, dofs_);
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return K;
  }
  [[nodiscard]] double seconds() const { return seconds_; }

 private:
  RigidBlockProblem<Dim> free_;
  std::vector<int> dofs_;
  Condenser condenser_;
  double seconds_ = 0.0;
};

}  // namespace

template <int Dim>
HingeResponse analyse_hinge(const mesh::HingeGeometry& hinge, std::shared_ptr<const MaterialLaw> law, double E, double nu,
                            const HingeAnalysisOptions& o) {
  using Problem = RigidBlockProblem<Dim>;
  hinge.validate();
  if (!(o.max_angle > 0.0 && o.max_angle < 0.5 * std::numbers::pi))
    throw flexgrip::InputError(
        fmt::format("hinges.max_angle: {:g} deg is not valid; expected 0 < θ_max < 90 deg", o.max_angle * 180.0 / std::numbers::pi));
  if (o.angle_intervals < 0)
    throw flexgrip::InputError("hinges.angle_intervals: " + std::to_string(o.angle_intervals) + " is not valid; expected >= 0");
  HingeResponse r;
  r.id = hinge.id;
  const double Eb = Dim == 2 && o.mode == PlaneMode::plane_strain ? E / (1.0 - nu * nu) : E;
  // the leaves' widths add up to h − 2g in either model
  r.formula_stiffness = Eb * (hinge.height - 2.0 * hinge.leaf_gap) * std::pow(hinge.thickness, 3) / 12.0 / hinge.leaf_length;

  const auto m = hinge_mesh<Dim>(hinge, o);
  const HyperelasticBody<Dim> body(m, law, o.mode);
  for (std::size_t g = 0; g < o.gauges.size(); ++g) o.gauges[g].validate(hinge, fmt::format("hinge {} gauge {}", hinge.id, g + 1));
  if constexpr (Dim == 2) r.gauges = o.gauges;
  const auto gauges = [&](const Eigen::VectorXd& u) {
    std::vector<double> out;
    if constexpr (Dim == 2)
      for (const auto& g : o.gauges) out.push_back(gauge_strain(m, u, hinge, g));
    return out;
  };
  r.elements = m.element_count();

  // small-angle stiffness: the condensed tangent of the undeformed hinge
  const Problem base(body, m, hinge_boundary<Dim>(m, o.support, 0.0, 0.0));
  r.dofs = base.size();
  BlockStiffness<Dim> block_stiffness(base);
  r.small_angle_stiffness = rotational_tangent(block_stiffness(base, Eigen::VectorXd::Zero(base.size()), 1.0), o.support);

  NewtonSolver solver(o.newton, o.steps);
  // the stroke, one sweep per side, checkpoints at k·θ_max/n
  std::vector<HingeCurvePoint> pos, neg;
  for (int side : {1, -1}) {
    if (o.angle_intervals == 0) break;  // small-angle stiffness only
    Problem p(body, m, hinge_boundary<Dim>(m, o.support, side * o.max_angle, 0.0));
    solver.reset_pattern();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
    double at = 0.0;
    for (int k = 1; k <= o.angle_intervals; ++k) {
      const double to = static_cast<double>(k) / o.angle_intervals;
      const SolveResult s = solver.solve(p, q, at, to);
      if (s.status != SolveStatus::converged) {
        r.status = SolveStatus::failed;
        r.last_converged_angle = side * s.load_reached * o.max_angle;
        r.message = fmt::format("hinge {}: sweep to {:+.1f} deg stopped at {:+.2f} deg: {}", hinge.id,
                                side * o.max_angle * 180 / std::numbers::pi, r.last_converged_angle * 180 / std::numbers::pi, s.message);
        break;
      }
      at = to;
      HingeCurvePoint c;
      const BlockReaction<Dim> b = p.block(0, q, to);
      c.angle = b.displacement(rotation_z<Dim>);
      c.moment = b.force(rotation_z<Dim>);
      c.centre_shift = b.displacement.template head<Dim>().norm();
      c.translation = b.displacement.template head<2>();
      c.tangent_stiffness = rotational_tangent(block_stiffness(p, q, to), o.support);
      const Eigen::VectorXd u = p.displacements(q, to);
      c.gauge_strains = gauges(u);
      const auto states = body.element_states(u);
      for (const auto& e : states) {
        c.max_principal_strain = std::max(c.max_principal_strain, e.max_principal_strain);
        c.max_von_mises = std::max(c.max_von_mises, e.von_mises);
      }
      if (side > 0 && k == o.angle_intervals) {
        r.displacement_at_max = u;
        r.states_at_max = states;
      }
      (side > 0 ? pos : neg).push_back(c);
    }
    if (r.status != SolveStatus::converged) break;
  }
  HingeCurvePoint zero;
  zero.tangent_stiffness = r.small_angle_stiffness;
  zero.gauge_strains.assign(Dim == 2 ? o.gauges.size() : 0, 0.0);  // the unloaded hinge is stress-free
  r.curve.assign(neg.rbegin(), neg.rend());
  r.curve.push_back(zero);
  r.curve.insert(r.curve.end(), pos.begin(), pos.end());

  // angle at which the allowable strain is reached (linear interpolation from θ = 0 outwards)
  double best = 0.0;
  for (const auto* side : {&pos, &neg}) {
    double prev_a = 0.0, prev_e = 0.0;
    for (const auto& c : *side) {
      if (c.max_principal_strain >= o.allowable_strain) {
        const double f = (o.allowable_strain - prev_e) / (c.max_principal_strain - prev_e);
        const double a = std::abs(prev_a + f * (c.angle - prev_a));
        if (!r.allowable_strain_reached || a < best) best = a;
        r.allowable_strain_reached = true;
        break;
      }
      prev_a = c.angle;
      prev_e = c.max_principal_strain;
    }
  }
  r.allowable_strain_angle = best;

  // stiffness under axial loads (θ held at 0, the load on the moving block)
  for (double N : o.axial_loads) {
    Problem p(body, m, hinge_boundary<Dim>(m, BlockSupport::free, 0.0, N));
    solver.reset_pattern();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
    const SolveResult s = solver.solve(p, q, 0.0, 1.0);
    if (s.status != SolveStatus::converged) {
      r.status = SolveStatus::failed;
      r.message = fmt::format("hinge {}: axial load {:g} N: {}", hinge.id, N, s.message);
      break;
    }
    r.axial.push_back({N, rotational_tangent(block_stiffness(p, q, 1.0), BlockSupport::free), gauges(p.displacements(q, 1.0)), {}});
    if (Dim != 2 || o.gauges.empty()) continue;
    // gauges: every angle of the stroke under this load, each solved from the unloaded state
    for (const auto& c : r.curve) {
      if (c.angle == 0.0) continue;
      Problem pa(body, m, hinge_boundary<Dim>(m, BlockSupport::free, c.angle, N));
      solver.reset_pattern();
      Eigen::VectorXd qa = Eigen::VectorXd::Zero(pa.size());
      const SolveResult sa = solver.solve(pa, qa, 0.0, 1.0);
      if (sa.status != SolveStatus::converged) {
        r.status = SolveStatus::failed;
        r.message =
            fmt::format("hinge {}: axial load {:g} N at {:+.1f} deg: {}", hinge.id, N, c.angle * 180 / std::numbers::pi, sa.message);
        break;
      }
      HingeCurvePoint loaded;
      loaded.angle = c.angle;
      loaded.gauge_strains = gauges(pa.displacements(qa, 1.0));
      r.axial.back().curve.push_back(loaded);
    }
    if (r.status != SolveStatus::converged) break;
  }

  // support stiffness at chosen angles
  for (double a : o.support_angles) {
    Problem p(body, m, hinge_boundary<Dim>(m, o.support, a, 0.0));
    solver.reset_pattern();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(p.size());
    const SolveResult s = solver.solve(p, q, 0.0, 1.0);
    if (s.status != SolveStatus::converged) {
      r.status = SolveStatus::failed;
      r.message = fmt::format("hinge {}: support stiffness at {:g} deg: {}", hinge.id, a * 180 / std::numbers::pi, s.message);
      break;
    }
    r.support.push_back({a, block_stiffness(p, q, 1.0)});
  }
  r.stats = solver.stats();
  r.stats.condensation_seconds = block_stiffness.seconds();
  return r;
}

template <int Dim>
std::vector<HingeResponse> analyse_hinges(const std::vector<mesh::HingeGeometry>& hinges, std::shared_ptr<const MaterialLaw> law, double E,
                                          double nu, const HingeAnalysisOptions& o, int threads, const HingeProgress& progress) {
  const int n = static_cast<int>(hinges.size());
  std::vector<HingeResponse> results(hinges.size());
  std::vector<std::exception_ptr> errors(hinges.size());
  std::atomic<int> next{0};
  std::mutex report;
  int done = 0;
  auto work = [&] {
    const SerialOpenMp serial;
    for (int i = next++; i < n; i = next++) {
      const auto k = static_cast<std::size_t>(i);
      try {
        results[k] = analyse_hinge<Dim>(hinges[k], law, E, nu, o);
      } catch (...) {
        errors[k] = std::current_exception();
        next = n;  // the table fails anyway: start no further hinge
        continue;
      }
      const std::lock_guard lock(report);
      ++done;
      if (progress) progress(results[k], done, n);
    }
  };
  const int workers = std::clamp(threads, 1, std::max(1, n));
  {
    const BlasThreads blas(1);
    std::vector<std::jthread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return results;
}

template std::vector<HingeResponse> analyse_hinges<2>(const std::vector<mesh::HingeGeometry>&, std::shared_ptr<const MaterialLaw>, double,
                                                      double, const HingeAnalysisOptions&, int, const HingeProgress&);
template std::vector<HingeResponse> analyse_hinges<3>(const std::vector<mesh::HingeGeometry>&, std::shared_ptr<const MaterialLaw>, double,
                                                      double, const HingeAnalysisOptions&, int, const HingeProgress&);
template HingeResponse analyse_hinge<2>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, double, double,
                                        const HingeAnalysisOptions&);
template HingeResponse analyse_hinge<3>(const mesh::HingeGeometry&, std::shared_ptr<const MaterialLaw>, double, double,
                                        const HingeAnalysisOptions&);

}  // namespace flexgrip::fem
