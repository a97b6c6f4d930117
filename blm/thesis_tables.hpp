#pragma once
/// @file The thesis's published reference numbers (thesis-notes §3–4), with the table each comes
/// from: what flexgrip's results are compared with. Values as printed, in the units named.

#include <array>
#include <vector>

namespace flexgrip::blm {

/// Largest eigenvalue λ1 of P_f at ū for a sensor subset, N² (Tables VII and VIII).
struct ThesisLambda1 {
  std::vector<int> sensors;  ///< empty: no sensor (Table VII, column 0)
  double lambda1 = 0.0;      ///< N²
};
/// No sensor, sensor 10 (Table VII); {2, 8, 10}, {8, 9, 10}, {5, 7, 10} (Table VIII).
[[nodiscard]] const std::vector<ThesisLambda1>& thesis_table_lambda1();

/// The control law's optimum with sensors 2, 8, 10 (Tables II/III, case 3), N.
struct ThesisControlOptimum {
  double external_force_y = 5.1, actuator_force_y = 36.6;
  double external_force_x = 11.6, actuator_force_x = 24.3;
};
[[nodiscard]] const ThesisControlOptimum& thesis_control_optimum();

/// Table III: (f_e,x [N], f_a [N], a_x [g], f_e,y [N], f_a [N], a_y [g]) for cases 1..3 (round,
/// no sensor; shaped, no sensor; shaped, sensors), as printed (a with the safety factor twice).
[[nodiscard]] const std::array<std::array<double, 6>, 3>& thesis_table_iii();

/// Table VI: hinge stiffness k of hinges 1..7, N·m/rad (printed as "k [n/degree]"; thesis-notes §4)
/// is mesh::thesis_table_vi_stiffness(), beside the hinge geometry it belongs to.

}  // namespace flexgrip::blm
