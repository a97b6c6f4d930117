#pragma once
/// @file Calibrating a study to measurements (`flexgrip calibrate`, docs/validation.md): free
/// study values with bounds and optional priors, fitted by weighted nonlinear least squares
/// (Ceres Solver's bounded Levenberg–Marquardt) to BLM matrices, to measured curves of contact
/// forces and sensor readings over the inputs, to pull-out forces and to measured leaf thicknesses.
///
/// The study library knows nothing of files: a problem carries a function that gives the study
/// for a vector of free values (the command line edits the study's TOML and reads it again, so a
/// trial value passes every check a file's value does). Values are in each free value's own unit
/// (the unit its file writes: mm, deg, N/mm), which keeps the fit well scaled.

#include "blm/blm_model.hpp"
#include "study/study.hpp"

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace flexgrip::study {

/// One study value the calibration may move, in `unit` (empty: dimensionless).
struct FreeValue {
  std::string key;  ///< where it is in the study, as the user wrote it ("gripper.contact_stiffness")
  std::string unit;
  double start = 0.0;  ///< the study's value
  double lower = 0.0, upper = 0.0;
  std::optional<double> prior_mean, prior_sigma;  ///< a Gaussian prior (both set or neither)
};

/// A BLM matrix to match: "f_bar", "J_f", "H_f", "L_f", "s_bar" or "J_s" (SI, the BlmModel's
/// shapes). Its residual is weight·(model − target)/‖target‖_F, so its share of the cost is
/// weight² times its squared relative Frobenius error.
struct MatrixTarget {
  std::string matrix;
  Eigen::MatrixXd value;
  double weight = 1.0;
};

/// A measured curve: the gripper holding object `x` at each row's inputs, with the contact forces
/// and sensor readings of some columns measured. Rows are solved in order, each from the last
/// (a loading path), with the study's friction.
struct CurveTarget {
  std::string name;  ///< for the residual table (the file)
  blm::ParamVector x;
  std::vector<blm::InputVector> inputs;  ///< one per row, N
  struct Column {
    std::string name;
    bool contact = true;  ///< a contact's force (N) or else a sensor's reading (SI)
    int index = 0;        ///< the contact's or sensor's index in the mechanism
    double sigma = 1.0;   ///< residual scale in SI: the column's residual is weight·(model − measured)/sigma
  };
  std::vector<Column> columns;
  Eigen::MatrixXd measured;  ///< rows × columns, SI
  double weight = 1.0;
};

/// Measured pull-out forces (the f_e,y at which the palm lets go) over the actuator force, against
/// the path friction model with the study's [gripper] friction (study::path_pull_outs). The
/// residual of each row is weight·(model − measured)/RMS(measured).
struct PullOutTarget {
  std::string name;
  std::vector<double> actuator, measured;  ///< N
  double weight = 1.0;
};

/// Measured leaves of the part as printed (a micrometer, a caliper, a CT scan): each reading's
/// residual is weight·(model − measured)/sigma, the model's leaf thickness that of the study,
/// hinges[id].thickness + leaf_offsets (mesh::HingeGeometry::leaf_thickness).
struct ThicknessTarget {
  std::string name;
  struct Reading {
    int hinge = 0;          ///< the hinge's id
    int leaf = 1;           ///< 1 the middle leaf, 2 the outer at +z, 3 the outer at −z
    double measured = 0.0;  ///< m
    double sigma = 1e-5;    ///< the reading's standard deviation, m
  };
  std::vector<Reading> readings;
  double weight = 1.0;
};

/// Thesis Table IV's control-law experiments (study::thesis_control_experiments): for each of its
/// three objects the control law's f_e,y and f_a and the PRBM's f_1, f_2 and f_5 under them,
/// against the measured values; each residual weight·(model − measured)/1 N.
struct ControlTarget {
  std::string name = "Table IV";
  double weight = 1.0;
};

struct CalibrationProblem {
  std::vector<FreeValue> free;
  /// The study at these free values (in their units). Throws InputError for values its checks
  /// refuse; the fit then treats the trial as a failed step.
  std::function<Study(const Eigen::VectorXd&)> study_at;
  std::vector<MatrixTarget> matrices;
  std::vector<CurveTarget> curves;
  std::vector<PullOutTarget> pull_outs;
  std::vector<ThicknessTarget> thicknesses;
  std::vector<ControlTarget> control_experiments;
  int max_iterations = 60;
  /// How the Jacobian is formed.
  enum class Derivatives {
    /// the PRBM's implicit derivatives: the equilibria move by dq/dv = −(∂R/∂q)⁻¹ ∂R/∂v, with the
    /// rate ∂R/∂v of the equilibrium equations between the mechanisms built at v ± Δv at a fixed
    /// state; nothing is solved again except pull-out paths
    implicit,
    differences  ///< central differences of residuals solved again at v ± Δv
  };
  Derivatives derivatives = Derivatives::implicit;
  /// Step Δv of either kind, relative to each value's scale (its bound range).
  double difference_step = 1e-5;
  /// Singular values of the scaled Jacobian below this fraction of the largest mark the values
  /// of their direction as not determined by the data.
  double identifiability = 1e-4;
  std::function<void(int iteration, double cost)> progress;  ///< after each accepted step
};

/// One data item's misfit before and after: the relative Frobenius error of a matrix, or the RMS
/// of a curve's residuals in its columns' units (forces N).
struct ItemMisfit {
  std::string name;
  std::string measure;  ///< "relative Frobenius", "RMS" (of residuals scaled as the item's) or "RMS / sigma" (readings)
  double before = 0.0, after = 0.0;
  std::vector<double> per_entry_before, per_entry_after;  ///< f_bar: per contact, relative; curves: per column RMS
  std::vector<std::string> entry_names;
};

struct CalibrationResult {
  Eigen::VectorXd values;  ///< fitted, in each free value's unit
  /// Same units; NaN-free: 0 when the data have no redundancy (m ≤ n) unless every residual
  /// states its σ (thicknesses and priors only: then from the σ's, inflated by a reduced χ² > 1).
  Eigen::VectorXd std_errors;
  Eigen::MatrixXd correlation;
  std::vector<bool> at_bound;
  /// Whether the standard errors are the data's stated σ's (inflated by a reduced χ² > 1) rather
  /// than scaled by the residual variance (see std_errors).
  bool stated_sigmas = false;
  Eigen::VectorXd singular_values;        ///< of the Jacobian in scaled values, descending
  std::vector<std::string> undetermined;  ///< keys the data do not determine (small singular values)
  std::vector<ItemMisfit> misfits;
  double cost_before = 0.0, cost_after = 0.0;  ///< ½ Σ r²
  int residual_count = 0;
  int iterations = 0, evaluations = 0;
  /// Jacobians formed, and how many of them by re-solved differences (all of them when asked;
  /// with implicit derivatives, those where a side's mechanism opened a contact or had no tangent)
  int jacobians = 0, difference_jacobians = 0;
  bool converged = false;
  std::string message;  ///< the solver's reason for stopping
  double seconds = 0.0;
};

/// Fits the free values. Throws InputError when the start fails (a free value outside its bounds,
/// or a study whose model cannot be solved at the start) and NoConvergence when the fit makes no
/// successful step from a start that works.
[[nodiscard]] CalibrationResult calibrate(const CalibrationProblem& problem);

/// The weighted residual vector at these values (what calibrate minimises, priors last), and the
/// per-item misfits when `misfits` is given. Throws what the model's solves throw.
[[nodiscard]] Eigen::VectorXd calibration_residuals(const CalibrationProblem& problem, const Eigen::VectorXd& values,
                                                    std::vector<ItemMisfit>* misfits = nullptr);

/// ∂r/∂values (r as calibration_residuals, values in their units) at these values, formed as
/// `problem.derivatives` says. Throws NoConvergence when the model cannot be solved beside them.
[[nodiscard]] Eigen::MatrixXd calibration_jacobian(const CalibrationProblem& problem, const Eigen::VectorXd& values);

/// The matrix of a BLM named as MatrixTarget::matrix; throws InputError listing the names.
[[nodiscard]] Eigen::MatrixXd blm_matrix(const blm::BlmModel& model, const std::string& name);

}  // namespace flexgrip::study
