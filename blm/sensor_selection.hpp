#pragma once
/// @file Sensor evaluation and selection (thesis §II-G, Tables VII/VIII, Table III).

#include "blm/blm_model.hpp"
#include "blm/control_law.hpp"
#include "blm/kalman.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace flexgrip::blm {

/// A candidate sensor: one row of J_z.
struct SensorCandidate {
  int id = 0;          ///< 1-based row of J_z (thesis Fig. 2 numbering)
  std::string kind;    ///< e.g. "link_force"
  std::string unit;    ///< SI unit of its reading: "m", "N" or "rad"
  double sigma = 0.0;  ///< noise standard deviation, SI (> 0)
  std::string name;    ///< e.g. "left coupler"; the id is its alias
};

/// The id of a candidate given by name or by its id written as a number ("8" or "left coupler").
/// Throws InputError listing the names when neither matches.
[[nodiscard]] int find_sensor(const std::vector<SensorCandidate>& candidates, const std::string& name_or_id);

/// Rows of J_z, noise variances and nominal readings of a set of sensors.
struct SensorModel {
  std::vector<int> ids;            ///< 1-based, in the order given
  Eigen::MatrixXd H;               ///< m×n_x
  Eigen::VectorXd noise_variance;  ///< m, SI²
  Eigen::VectorXd nominal;         ///< s̄ rows, m, SI
};

/// Builds the sensor model of `ids` from the candidates. Throws InputError for an unknown or
/// repeated id, or an id beyond the model's sensor rows.
[[nodiscard]] SensorModel make_sensor_model(const BlmModel& model, const std::vector<SensorCandidate>& candidates,
                                            const std::vector<int>& ids);

/// Posterior for `ids` given readings (m values, SI); readings empty = nominal readings.
[[nodiscard]] Posterior estimate_parameters(const Gaussian& prior, const SensorModel& sensors, const Eigen::VectorXd& readings);

/// Monte-Carlo settings. Every subset is scored on the same sampled objects and the same
/// noise draws (common random numbers), so differences between subsets are not sampling noise.
struct MonteCarloOptions {
  int samples = 10000;     ///< sampled objects (≥ 1; 0 disables the Monte-Carlo metrics)
  std::uint64_t seed = 1;  ///< generator seed
};

/// Sampled objects and standard-normal sensor noise.
struct MonteCarloSamples {
  Eigen::MatrixXd dx;     ///< n_x×N, m: sampled x − x̄ from the prior
  Eigen::MatrixXd noise;  ///< n_s×N, standard normal
};

[[nodiscard]] MonteCarloSamples draw_samples(const Gaussian& prior, int n_sensors, const MonteCarloOptions& options);

/// The metrics of one sensor subset.
struct SubsetEvaluation {
  std::vector<int> sensors;            ///< ids; empty = no sensor
  ForceVector eigenvalues_nominal;     ///< of P_f at ū, descending, N²
  ControlResult control_x;             ///< control law at x̂ = x̄, external force along x
  ControlResult control_y;             ///< ... along y
  ForceVector eigenvalues_at_optimum;  ///< of P_f at the y optimum's f_a (ū if infeasible), N²
  double mean_abs_param_error = 0;     ///< mean over samples and parameters of |x̂_j − x_j|, m
  double mean_param_error_norm = 0;    ///< mean over samples of ‖x̂ − x‖₂, m
  ForceVector mean_abs_force_error;    ///< mean |f̂_i − f_i| at ū, n_c, N
  bool sampled = false;                ///< the three Monte-Carlo metrics above were computed
  int rank = 0;                        ///< 1 = best, by the ranking rule
};

/// The most Monte-Carlo objects a study may ask for: 10⁶ take 86 s and 620 MB for 176 subsets on
/// 2 cores (10⁷ exhausted the memory inside the parallel loop).
inline constexpr int max_monte_carlo_samples = 1'000'000;

/// Options of a sensor study.
struct SelectionOptions {
  int max_subset_size = 3;  ///< every subset of 1..max sensors
  /// The best-ranked subsets that get the Monte-Carlo metrics (the ranking uses the control law
  /// alone): 1 000 of the 4 526 subsets of up to 3 of 30 candidates; every one of the thesis's 176.
  int monte_carlo_subsets = 1000;
  MonteCarloOptions monte_carlo;
  ControlOptions control;
  Direction rank_direction = Direction::y;  ///< ranking axis
};

/// Evaluates one subset on given samples (samples.dx.cols() may be 0).
[[nodiscard]] SubsetEvaluation evaluate_subset(const BlmModel& model, const Gaussian& prior, const std::vector<SensorCandidate>& candidates,
                                               const std::vector<int>& ids, const MonteCarloSamples& samples,
                                               const SelectionOptions& options);

/// Ranking rule: feasible subsets by the largest external force along the ranking axis,
/// then along the other axis; infeasible ones after them by their least violation.
/// Returns true when a ranks before b.
[[nodiscard]] bool ranks_before(const SubsetEvaluation& a, const SubsetEvaluation& b, Direction axis);

/// Every subset of 1..max_subset_size candidates, plus the empty set, ranked (rank filled in)
/// and returned in rank order; the first monte_carlo_subsets of them carry the Monte-Carlo
/// metrics (`sampled`). 10 candidates, size 3: 175 subsets + 1.
[[nodiscard]] std::vector<SubsetEvaluation> evaluate_all_subsets(const BlmModel& model, const Gaussian& prior,
                                                                 const std::vector<SensorCandidate>& candidates,
                                                                 const SelectionOptions& options);

/// Greedy forward selection from `start` (ids; empty: no sensor): at each size, add the candidate
/// that ranks best. Returns the chosen set at every size |start|+1..max_size. Started from the
/// best subset of evaluate_all_subsets' largest size, it continues the exhaustive search beyond
/// the size that search can afford.
[[nodiscard]] std::vector<SubsetEvaluation> greedy_selection(const BlmModel& model, const Gaussian& prior,
                                                             const std::vector<SensorCandidate>& candidates, int max_size,
                                                             const SelectionOptions& options, const std::vector<int>& start = {});

/// The three cases of thesis Table III.
struct ControlCases {
  SubsetEvaluation round_no_sensors;     ///< case 1: round object, no variation, no sensors
  SubsetEvaluation shaped_no_sensors;    ///< case 2: shaped object, no sensors
  SubsetEvaluation shaped_with_sensors;  ///< case 3: shaped object, the given sensors
};

[[nodiscard]] ControlCases control_cases(const BlmModel& model, const Gaussian& prior, const std::vector<SensorCandidate>& candidates,
                                         const std::vector<int>& best_sensors, const SelectionOptions& options);

}  // namespace flexgrip::blm
