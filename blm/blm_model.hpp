#pragma once
/// @file The bi-linear force model (BLM) of a gripper holding an object.
///
/// Conventions (docs/conventions.md, thesis-notes §1–2). Every size is the model's own:
/// - object parameters x (n_x, metres): the object's reference point and its circles' centres
///   relative to it, (x_o, y_o, x_1, y_1, ..., x_n, y_n), n_x = 2 + 2·n_circles (the thesis:
///   five circles, 12 parameters; contacts 1 left proximal, 2 left distal, 3 right proximal,
///   4 right distal, 5 palm);
/// - contact forces f (n_c, newtons), sensor readings z (n_s, SI);
/// - inputs u (n_u, newtons): (f_e,x, f_e,y, f_a,1, ..., f_a,k), the external force on the object
///   and the actuator forces; the control law sets one of them, `actuator` (the thesis: u_3);
/// - deviations Δx = x − x̄, Δu = u − ū;
/// - contact forces  f(x, u) ≈ f̄ + (J_f + H_f·Δf_a)·Δx + L_f·Δu            (thesis eq. 3)
/// - sensor readings z(x)    ≈ s̄ + J_z·Δx, at u = ū                       (thesis eq. 5)

#include <Eigen/Core>
#include <string>
#include <vector>

namespace flexgrip::blm {

// The roles of the vectors and matrices; their sizes are the model's (n_x, n_c, n_u).
using ParamVector = Eigen::VectorXd;    ///< n_x
using ParamMatrix = Eigen::MatrixXd;    ///< n_x × n_x
using ForceVector = Eigen::VectorXd;    ///< n_c
using ForceMatrix = Eigen::MatrixXd;    ///< n_c × n_c
using ForceJacobian = Eigen::MatrixXd;  ///< n_c × n_x
using InputVector = Eigen::VectorXd;    ///< n_u
using InputJacobian = Eigen::MatrixXd;  ///< n_c × n_u

/// Index of the external force components in u; the actuator forces follow them.
enum class Input : int { external_x = 0, external_y = 1 };

/// Parameter names of an object of `circles` circles: x_o, y_o, x_1, y_1, ... (without the
/// reference point: x_1, y_1, ...).
[[nodiscard]] std::vector<std::string> object_param_names(int circles, bool reference_point = true);

/// Linearisation of a gripper–object pair at (x̄, ū). Every matrix is in the orientation
/// used in computation (rows = outputs), SI units.
struct BlmModel {
  std::string name;       ///< where the matrices come from, e.g. "thesis"
  ParamVector x_bar;      ///< nominal object parameters, n_x, m
  InputVector u_bar;      ///< nominal inputs, n_u, N
  ForceVector f_bar;      ///< nominal contact forces, n_c, N
  ForceJacobian J_f;      ///< ∂f/∂x, n_c×n_x, N/m
  ForceJacobian H_f;      ///< ∂²f/∂f_a∂x of the controlled actuator, n_c×n_x, 1/m
  InputJacobian L_f;      ///< ∂f/∂u, n_c×n_u, N/N
  Eigen::VectorXd s_bar;  ///< nominal sensor readings, n_s, SI (m, N or rad)
  Eigen::MatrixXd J_z;    ///< ∂z/∂x, n_s×n_x, SI per metre
  int actuator = 2;       ///< index in u of the actuator force the control law sets (≥ 2)
  /// Names of the contacts, parameters, inputs and sensor rows; empty: f1.., x_o, y_o, x_1..,
  /// f_e,x, f_e,y, f_a.., z1.. (the thesis's numbering).
  std::vector<std::string> contact_names, param_names, input_names, sensor_names;

  [[nodiscard]] int param_count() const { return static_cast<int>(x_bar.size()); }
  [[nodiscard]] int contact_count() const { return static_cast<int>(f_bar.size()); }
  [[nodiscard]] int input_count() const { return static_cast<int>(u_bar.size()); }
  /// Number of sensor rows.
  [[nodiscard]] int sensor_count() const { return static_cast<int>(s_bar.size()); }

  /// Name of contact i (0-based), of parameter j, of input k, of sensor row r.
  [[nodiscard]] std::string contact_name(int i) const;
  [[nodiscard]] std::string param_name(int j) const;
  [[nodiscard]] std::string input_name(int k) const;
  [[nodiscard]] std::string sensor_name(int r) const;

  /// Nominal force of the controlled actuator, N.
  [[nodiscard]] double actuator_bar() const { return u_bar(actuator); }

  /// J_f + H_f·Δf_a: the force Jacobian at actuator force f_a = ū_3 + Δf_a.
  /// @param delta_fa  actuator force change, N
  [[nodiscard]] ForceJacobian force_jacobian(double delta_fa) const { return J_f + H_f * delta_fa; }

  /// Contact forces of the bi-linear model, N.
  /// @param x  object parameters, n_x, m
  /// @param u  inputs, n_u, N
  [[nodiscard]] ForceVector contact_forces(const ParamVector& x, const InputVector& u) const;

  /// Sensor readings of the linear sensor model at ū, SI.
  /// @param x  object parameters, n_x, m
  [[nodiscard]] Eigen::VectorXd sensor_readings(const ParamVector& x) const;

  /// Throws InputError when a size is inconsistent (naming the matrix, its shape and the one
  /// expected), a name list has the wrong length or a repeated name, or an entry is not finite.
  void validate() const;
};

/// The mirror image about a symmetry plane x = const: x ↦ M·x with the object's x-coordinates
/// negated and circle c swapped with circle_partner[c] (0-based; a circle on the plane is its
/// own partner); with or without the reference point (x_o, y_o) first. M is its own inverse.
/// Throws InputError unless the partners pair up.
[[nodiscard]] ParamMatrix mirror_params(const std::vector<int>& circle_partner, bool reference_point = true);
/// The thesis gripper's: circles 1↔3, 2↔4, 5 fixed.
[[nodiscard]] ParamMatrix mirror_params();

/// Contact permutation under mirroring as an n_c×n_c matrix (contact i ↔ partner[i]).
[[nodiscard]] ForceMatrix mirror_contacts(const std::vector<int>& contact_partner);
/// The thesis gripper's: 1↔3, 2↔4, 5 fixed.
[[nodiscard]] ForceMatrix mirror_contacts();

}  // namespace flexgrip::blm
