#pragma once
/// @file Chance-constrained control law (thesis eqs. 11–15), solved exactly.
///
/// For an actuator force f_a and an external force f_e along a pull-out direction
/// (cos α, sin α), the 2·n_c constraints
///   f̂_i − s·σ_i ≥ f_min,i   and   f̂_i + s·σ_i ≤ f_max,i,   i = 1..n_c,   σ_i = sqrt(P_f,ii(f_a))
/// are each affine in f_e. f̂_i is affine in f_a and σ_i is the norm of an affine function of
/// f_a, so every constraint margin c_j(f_a) is concave. An input is admissible when the
/// constraints hold for every load between 0 and f_e (the object is held at rest and while it
/// accelerates), i.e. at f_e = 0 and at f_e. The admissible actuator forces form an interval
/// and the largest admissible f_e is a concave function of f_a on it, so the optimum is the
/// maximum of a concave function: found by bisection on the sign of its (super)derivative to
/// machine precision, with no grid of actuator increments.

#include "blm/blm_model.hpp"

#include <string>
#include <utility>
#include <vector>

namespace flexgrip::blm {

/// The named pull-out directions of the external force on the object: x (α = 0) and y (α = 90°).
enum class Direction { x, y };

[[nodiscard]] std::string to_string(Direction d);

/// α of a named direction, rad.
[[nodiscard]] double angle_of(Direction d);

/// (cos α, sin α), exact for the multiples of 90° (cos(π/2) evaluates to 6e-17, not 0).
[[nodiscard]] Eigen::Vector2d pull_out_direction(double angle);

/// Options of the control law.
struct ControlOptions {
  double z_score = 1.645;       ///< s, dimensionless (one-sided 95 % per constraint)
  double force_bound = 15.35;   ///< f_max of every contact without its own, N (apple pericarp damage, thesis §II-C)
  double actuator_min = 0.0;    ///< smallest actuator force the actuator can give, N
  double actuator_max = 100.0;  ///< largest actuator force, N
  /// Per-contact bounds, n_c each, N; empty: force_bound above and 0 below for every contact.
  /// f_min,i > 0 asks contact i to keep at least that force (to stay in contact).
  std::vector<double> upper_bounds, lower_bounds;

  /// f_max,i and f_min,i of contact i (0-based), N.
  [[nodiscard]] double upper_bound(int i) const;
  [[nodiscard]] double lower_bound(int i) const;
};

enum class ConstraintSide { lower, upper };

/// One of the 2·n_c chance constraints.
struct Constraint {
  int contact = 1;  ///< 1..n_c
  ConstraintSide side = ConstraintSide::lower;
};

[[nodiscard]] std::string to_string(const Constraint& c);  ///< e.g. "f1 upper"

enum class ControlStatus {
  feasible,    ///< an optimum exists
  infeasible,  ///< no actuator force holds the object even at rest
  unbounded    ///< no constraint limits the external force along this axis
};

[[nodiscard]] std::string to_string(ControlStatus s);

/// Result of the control law.
struct ControlResult {
  ControlStatus status = ControlStatus::infeasible;
  Direction direction = Direction::y;  ///< the named direction (meaningful when angle is 0 or 90°)
  double angle = 1.5707963267948966;   ///< pull-out direction α, rad
  double external_force = 0.0;         ///< f_e at the optimum (0 when infeasible), N
  double actuator_force = 0.0;         ///< f_a at the optimum (or where the violation is least), N
  std::vector<Constraint> active;      ///< constraints with zero margin at the optimum
  bool at_actuator_limit = false;      ///< the optimum lies on the actuator range's end
  double min_violation = 0.0;          ///< infeasible: the least achievable worst violation, N
  ForceVector forces;                  ///< f̂ at the optimum, n_c, N
  ForceVector sigma;                   ///< sqrt(diag P_f) at the optimum, n_c, N
  int iterations = 0;                  ///< bisection steps, all stages
};

/// The constraint set for one estimate, one axis and one set of options.
class ControlProblem {
 public:
  /// @param x_hat  estimated parameters, n_x, m
  /// @param P      their covariance, n_x×n_x, m²
  /// Throws InputError for options out of range, bounds of the wrong count or f_min ≥ f_max.
  ControlProblem(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, Direction direction, const ControlOptions& options);
  /// @param angle  pull-out direction α, rad: f_e acts along (cos α, sin α)
  ControlProblem(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, double angle, const ControlOptions& options);

  /// Margin of constraint j (0..2n_c−1: contact j/2, lower if even) at (f_a, f_e), N; ≥ 0 holds.
  [[nodiscard]] double margin(int j, double fa, double fe) const;
  /// Number of constraints, 2·n_c.
  [[nodiscard]] int constraint_count() const { return 2 * static_cast<int>(piece_.size()); }
  /// Smallest margin of all 2·n_c at (f_a, f_e), N.
  [[nodiscard]] double worst_margin(double fa, double fe) const;
  /// Largest f_e admissible at f_a; negative when f_e = 0 itself is not admissible, N.
  [[nodiscard]] double max_external_force(double fa) const;
  /// The exact optimum over the actuator range.
  [[nodiscard]] ControlResult solve() const;

  /// How the optimum of this problem (`optimum` = solve(), feasible) moves as the problem moves
  /// from `minus` to `plus`: the same problem built at v − Δ and v + Δ of some design value v
  /// (the BLM, the covariance, the bounds or the actuator range changed; the contacts the same).
  /// The envelope theorem through the active constraints, with their rates at the fixed optimum
  /// (c_j and b_j of `plus` less those of `minus`, over 2Δ): one active constraint at an interior
  /// maximum moves f_e by its rate alone; two crossing ones move f_a to where they still cross; an
  /// actuator limit, or the end of the admissible range, moves f_a with it. d f_e/dv and d f_a/dv.
  /// Throws std::invalid_argument for an optimum that is not feasible.
  [[nodiscard]] std::pair<double, double> optimum_rate(const ControlResult& optimum, const ControlProblem& minus,
                                                       const ControlProblem& plus, double delta) const;

 private:
  struct Piece {
    double alpha, beta;   // f̂_i = alpha + beta·Δf_a (without the f_e term)
    double A, B, C;       // σ_i² = A + 2BΔf_a + CΔf_a²
    double load;          // L_f(i, ·) along the pull-out direction
    double lower, upper;  // f_min,i, f_max,i
  };
  // c_j(f_a): margin at f_e = 0, and its derivative; b_j: coefficient of f_e
  void constraint(int j, double fa, double& c, double& dc, double& b) const;
  [[nodiscard]] double sigma(int i, double fa) const;

  Direction direction_;
  double angle_;
  ControlOptions options_;
  double fa_bar_;
  std::vector<Piece> piece_;
};

/// Throws InputError unless `x_hat` (n_x, m) is finite and `P` (n_x x n_x, m^2) is a finite,
/// symmetric, positive semi-definite covariance: the control law's own inputs, checked wherever
/// they come from (a Kalman update, Python, a file).
void check_estimate(const ParamVector& x_hat, const ParamMatrix& P);

/// Convenience: ControlProblem(...).solve().
[[nodiscard]] ControlResult solve_control(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, Direction direction,
                                          const ControlOptions& options);
[[nodiscard]] ControlResult solve_control(const BlmModel& model, const ParamVector& x_hat, const ParamMatrix& P, double angle,
                                          const ControlOptions& options);

/// Largest admissible acceleration, thesis eq. 15: a = f_e/(m·k), m/s².
/// @param external_force  N;  @param mass  kg (> 0);  @param safety_factor  k (≥ 1)
[[nodiscard]] double acceleration(double external_force, double mass, double safety_factor);

/// The thesis's Table III convention f_e/(m·k²·g) in g, which applies k twice; for comparison
/// only.
[[nodiscard]] double thesis_acceleration_g(double external_force, double mass, double safety_factor);

inline constexpr double standard_gravity = 9.80665;  ///< m/s²

}  // namespace flexgrip::blm
