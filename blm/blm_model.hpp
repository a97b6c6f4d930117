#pragma once
/// @file The bi-linear force model (BLM) of a gripper holding an object.
///
/// Conventions (docs/conventions.md, thesis-notes §1–2):
/// - object parameters x (12, metres): (x_o, y_o, x_1, y_1, ..., x_5, y_5); contacts
///   1 left proximal, 2 left distal, 3 right proximal, 4 right distal, 5 palm;
/// - inputs u (3, newtons): (f_e,x, f_e,y, f_a);
/// - deviations Δx = x − x̄, Δu = u − ū;
/// - contact forces  f(x, u) ≈ f̄ + (J_f + H_f·Δf_a)·Δx + L_f·Δu            (thesis eq. 3)
/// - sensor readings z(x)    ≈ s̄ + J_z·Δx, at u = ū                       (thesis eq. 5)

#include <Eigen/Core>
#include <string>

namespace flexgrip::blm {

inline constexpr int n_params = 12;   ///< object parameters
inline constexpr int n_contacts = 5;  ///< contact forces
inline constexpr int n_inputs = 3;    ///< (f_e,x, f_e,y, f_a)

using ParamVector = Eigen::Matrix<double, n_params, 1>;
using ParamMatrix = Eigen::Matrix<double, n_params, n_params>;
using ForceVector = Eigen::Matrix<double, n_contacts, 1>;
using ForceMatrix = Eigen::Matrix<double, n_contacts, n_contacts>;
using ForceJacobian = Eigen::Matrix<double, n_contacts, n_params>;
using InputVector = Eigen::Matrix<double, n_inputs, 1>;
using InputJacobian = Eigen::Matrix<double, n_contacts, n_inputs>;

/// Index of each input in u.
enum class Input : int { external_x = 0, external_y = 1, actuator = 2 };

/// Linearisation of a gripper–object pair at (x̄, ū). Every matrix is in the orientation
/// used in computation (rows = outputs), SI units.
struct BlmModel {
  std::string name;       ///< where the matrices come from, e.g. "thesis"
  ParamVector x_bar;      ///< nominal object parameters, 12, m
  InputVector u_bar;      ///< nominal inputs, 3, N
  ForceVector f_bar;      ///< nominal contact forces, 5, N
  ForceJacobian J_f;      ///< ∂f/∂x, 5×12, N/m
  ForceJacobian H_f;      ///< ∂²f/∂f_a∂x, 5×12, 1/m
  InputJacobian L_f;      ///< ∂f/∂u, 5×3, N/N
  Eigen::VectorXd s_bar;  ///< nominal sensor readings, n_s, SI (m, N or rad)
  Eigen::MatrixXd J_z;    ///< ∂z/∂x, n_s×12, SI per metre

  /// Number of sensor rows.
  [[nodiscard]] int sensor_count() const { return static_cast<int>(s_bar.size()); }

  /// J_f + H_f·Δf_a: the force Jacobian at actuator force f_a = ū_3 + Δf_a.
  /// @param delta_fa  actuator force change, N
  [[nodiscard]] ForceJacobian force_jacobian(double delta_fa) const { return J_f + H_f * delta_fa; }

  /// Contact forces of the bi-linear model, N.
  /// @param x  object parameters, 12, m
  /// @param u  inputs, 3, N
  [[nodiscard]] ForceVector contact_forces(const ParamVector& x, const InputVector& u) const;

  /// Sensor readings of the linear sensor model at ū, SI.
  /// @param x  object parameters, 12, m
  [[nodiscard]] Eigen::VectorXd sensor_readings(const ParamVector& x) const;

  /// Throws InputError when a size is inconsistent or an entry is not finite.
  void validate() const;
};

/// The mirror image about the gripper's symmetry plane: x ↦ M·x with x-coordinates negated
/// and left/right circles swapped. M is its own inverse.
[[nodiscard]] ParamMatrix mirror_params();

/// Contact permutation under mirroring (1↔3, 2↔4, 5 fixed) as a 5×5 matrix.
[[nodiscard]] ForceMatrix mirror_contacts();

}  // namespace flexgrip::blm
