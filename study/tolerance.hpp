#pragma once
/// @file The printer's tolerances carried to what the robot sees (`flexgrip tolerance`,
/// docs/manufacturing.md): printed instances of the design drawn from the study's
/// [manufacturing] process, each with its own hinge models (2-D FEM) and PRBM, run under the
/// control law as the robot runs it — the nominal design's regenerated BLM, its sensors and its
/// prior — on sampled objects. Held, dropped and crushed over shape × print uncertainty, with a
/// Clopper–Pearson interval, the pull-out's spread and which tolerance matters most.

#include "study/manufacturing.hpp"
#include "study/study.hpp"
#include "study/sweep.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace flexgrip::study {

/// A two-sided interval on a probability.
struct BinomialInterval {
  double lower = 0.0, upper = 1.0;
};

/// Clopper & Pearson (1934) exact interval at `confidence` for `successes` out of `trials`:
/// lower = B⁻¹(α/2; k, n−k+1), upper = B⁻¹(1−α/2; k+1, n−k) (0 at k = 0, 1 at k = n), α = 1 −
/// confidence. Non-integer counts (effective counts of correlated trials) are taken as they are.
/// Throws InputError unless 0 ≤ successes ≤ trials, trials > 0 and confidence in (0, 1).
[[nodiscard]] BinomialInterval clopper_pearson(double successes, double trials, double confidence = 0.95);

/// How hinge models of a printed instance are made.
enum class PrintedHingeModel {
  /// Each hinge's 2-D FEM solved at a few leaf thicknesses across the tolerance (Chebyshev
  /// nodes) once; an instance's model is the interpolant at its thickness, scaled exactly for its
  /// modulus and leaf width (reduction::scaled). Measured against `solved` in the tests.
  interpolated,
  solved  ///< each instance's hinges solved by the FEM (the reference)
};

struct ToleranceOptions {
  int instances = 1000;  ///< printed grippers
  int objects = 200;     ///< sampled objects per printed gripper (the grasp check's)
  std::uint64_t seed = 11;
  int threads = 0;  ///< 0: one per core
  PrintedHingeModel hinge_model = PrintedHingeModel::interpolated;
  int thickness_nodes = 7;   ///< nodes of the interpolant, 3..15
  double confidence = 0.95;  ///< of the interval on P(held)
  /// Only instances first..first+count−1 (an MPI rank's share): the draws of instance i do not
  /// depend on which are run. count < 0: all from first.
  int first = 0, count = -1;
  std::function<void(int done, int total)> progress;  ///< after each instance
};

/// One printed gripper: its deviations from the drawing and how its grasps went.
struct PrintedGripper {
  int index = 0;
  std::vector<double> thickness, height, gap;  ///< per TFCH hinge (study order): the draw, m (offset not included)
  std::vector<std::array<double, 3>> leaf;     ///< per TFCH hinge, each leaf's own draw on top of its hinge's, m
  double modulus_factor = 1.0;                 ///< E/E_nominal
  int held = 0, crushed = 0, dropped = 0, infeasible = 0, failed = 0;
  double mean_external_force = 0.0;    ///< mean f_e the control law allowed on its objects, N
  std::vector<double> contact_forces;  ///< the instance's frictionless nominal grasp at x̄, ū (its f̄), N
  std::string error;                   ///< empty: its PRBM had a nominal grasp (else every object counts as failed)
};

/// What share of the variance of the instances' held fraction one tolerance explains.
struct VarianceShare {
  std::string name;  ///< "hinges[3].thickness", "material.youngs_modulus", …
  /// First-order Sobol index Var(E[y | x])/Var(y), estimated from the instances themselves
  /// (given data: the draws of x in √n bins of equal count, the bias of the bins' noise,
  /// (B − 1)/(n − 1) of the rest, taken off). Captures a nonlinear main effect.
  double main_effect = 0.0;
  /// β²/Var(y) of a linear least-squares fit on the standardised draws: the part the
  /// first-order (linear) propagation sees.
  double linear = 0.0;
  double slope = 0.0;  ///< β: held fraction per standard deviation of the input
};

struct ToleranceResult {
  Manufacturing process;
  std::vector<RuleViolation> violations;
  std::vector<int> hinge_ids;             ///< the TFCH hinges, in the order of PrintedGripper's vectors
  int objects = 0;                        ///< per instance
  int instances_total = 0;                ///< of the whole study (options.instances)
  std::vector<PrintedGripper> instances;  ///< those run
  // the nominal design (as drawn), on the same control law
  int nominal_held = 0;
  BinomialInterval nominal_interval;           ///< Clopper–Pearson on nominal_held of `objects`
  std::vector<double> nominal_contact_forces;  ///< f̄ of the design as drawn, N
  // over all instances run × objects
  long long trials = 0, held = 0, crushed = 0, dropped = 0, infeasible = 0, failed = 0;
  double p_held = 0.0;
  /// Objects of one instance share its print: the interval is Clopper–Pearson on the effective
  /// count n/deff, deff = 1 + (m − 1)ρ (Kish), ρ the intra-instance correlation of held.
  double design_effect = 1.0;
  BinomialInterval interval;
  double confidence = 0.95;
  std::vector<double> external_force_quantiles;  ///< 5, 50, 95 % of the instances' mean f_e, N
  std::vector<VarianceShare> shares;             ///< largest main effect first; empty with fewer than 10 instances per input
  int hinge_solves = 0;                          ///< 2-D FEM hinge solves
  double seconds = 0.0;
};

/// Every instance's draws are made from `seed` and its index alone. Throws InputError when the
/// study has no [manufacturing] table or no TFCH hinge, or for options out of range; NoConvergence
/// when the nominal design has no grasp. An instance whose PRBM finds no grasp is recorded.
[[nodiscard]] ToleranceResult tolerance_study(const Study& s, const ToleranceOptions& options = {});

/// The grasp margins (GraspCheck::margins) of the first `instances` printed instances of design
/// `s` (its [manufacturing] process, the draws of `seed`: tolerance_study's), `objects` each,
/// instance after instance, under the robot's `controller` BLM and `sensors` (empty: the
/// study's chosen ones), with interpolated hinge models from `cache`: the robust held
/// constraint's joint samples over shape × print (study/optimize.hpp). A print without a
/// nominal grasp gives −f_bound for each of its objects. Throws InputError without a process.
struct PrintedMargins {
  std::vector<double> margins;
  int held = 0;  ///< of them, held (margin > 0)
};
[[nodiscard]] PrintedMargins printed_margins(const Study& s, const blm::BlmModel& controller, const std::vector<int>& sensors,
                                             int instances, int objects, std::uint64_t seed, HingeCache& cache, int threads = 1);

/// The totals, interval and shares of `r.instances` again (after instances from several runs —
/// MPI ranks — were put together in index order).
void summarise(ToleranceResult& r);

}  // namespace flexgrip::study
