#include "blm/thesis_dataset.hpp"

#include <cmath>

namespace flexgrip::blm {

namespace {

constexpr double mm = 1e-3;

ParamVector params_mm(std::initializer_list<double> values) {
  ParamVector x(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double v : values) x(i++) = v * mm;
  return x;
}

}  // namespace

BlmModel thesis_dataset() {
  BlmModel m;
  m.name = "thesis";
  m.x_bar = params_mm({0, -102.0, -4.8, 1.5, -2.9, -4.0, 4.8, 1.5, 2.9, -4.0, 0, 5.0});
  m.u_bar.resize(3);
  m.u_bar << 0.0, 0.0, 20.0;
  m.f_bar.resize(5);
  m.f_bar << 8.042, 2.763, 8.042, 2.763, 1.073;

  // Appendix C prints these 12×5 (rows = parameters); stored here as printed and transposed.
  Eigen::Matrix<double, 12, 5> jf_printed;
  jf_printed << -33.1, 63.2, 33.1, -63.2, 0,  //
      4.1, -16.7, 4.1, -16.7, -19.0,          //
      -937.1, 614.9, -640.1, 50.4, 1253.9,    //
      403.6, -222.9, 271.9, 56.5, -386.3,     //
      274.7, -387.0, 10.8, 114.3, -311.0,     //
      603.6, -767.3, 33.4, 292.3, -558.0,     //
      640.1, -50.4, 937.1, -614.9, -1253.9,   //
      271.9, 56.5, 403.6, -222.9, -386.3,     //
      -10.8, -114.3, -274.7, 387.0, 310.9,    //
      33.4, 292.3, 603.6, -767.3, -558.0,     //
      0, 0, 0, 0, 0,                          //
      -1308.4, 624.6, -1308.4, 624.6, 1869.8;
  m.J_f = jf_printed.transpose();

  Eigen::Matrix<double, 12, 5> hf_printed;
  hf_printed << -1.5, 2.7, 1.5, -2.7, 0,    //
      0.26, 0.71, 0.26, 0.71, 0.43,         //
      -40.1, 27.76, -25.29, 2.22, 54.75,    //
      17.8, -10.1, 11.45, 2.64, -17.0,      //
      13.69, -18.27, 0.36, 4.61, -15.13,    //
      26.67, -27.62, 1.49, 11.95, -18.19,   //
      25.29, -2.22, 40.14, -27.76, -54.75,  //
      11.45, 2.64, 17.8, -10.1, -17.0,      //
      0.36, -4.61, -13.69, 18.27, 15.13,    //
      1.49, 11.95, 26.67, -27.62, -18.19,   //
      0, 0, 0, 0, 0,                        //
      -57.16, 22.44, -57.16, 22.44, 69.92;
  m.H_f = hf_printed.transpose();

  // Columns: f_e,x (antisymmetric, corrected), f_e,y (sign corrected), f_a.
  m.L_f.resize(5, 3);
  m.L_f << 0.41, 0.0, 0.39,  //
      0.25, 0.0, 0.24,       //
      -0.41, 0.0, 0.39,      //
      -0.25, 0.0, 0.24,      //
      0.0, -0.99, 0.24;

  m.s_bar.resize(10);
  m.s_bar << -0.011, -10.03, -10.03, -0.228, 0.157, 0.228, -0.157, -11.386, -11.386, -0.627;

  Eigen::Matrix<double, 12, 10> js_printed;
  js_printed << 0, -46.45, 46.45, 0, 0.81, 0, 0.81, -64.79, 64.79, 0,                 //
      -0.03, -0.2, -0.00, -0.63, 0.41, 0.63, -0.41, 5, 5, 18.95,                      //
      -0.38, -192.46, 187.24, -7.99, 19.26, 7.99, -12.47, -230.25, 299.75, -1253.93,  //
      0.09, 191.98, -190.67, 2.0, -4.82, -2.0, 3.12, 251.31, -268.71, 386.34,         //
      -0.09, 166.0, -167.25, -1.91, -2.98, 1.91, -2.99, 251.3, -213.91, 310.9,        //
      -0.23, 426.88, -430.03, -4.83, -7.53, 4.83, -7.56, 644.98, -550.51, 558.01,     //
      0.38, -187.24, 192.46, 7.99, -12.47, -7.99, 19.26, -299.75, 230.25, 1253.93,    //
      0.09, -190.67, 191.98, 2.0, -3.12, -2.0, 4.82, -268.71, 251.31, 386.34,         //
      0.09, 167.25, -166.0, 1.91, -2.99, -1.91, -2.98, 213.91, -251.3, -310.9,        //
      -0.23, -430.03, 426.88, -4.83, 7.56, 4.83, 7.53, -550.51, 644.98, 558.01,       //
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,                                                   //
      0.24, 1.64, 1.64, 5.03, 8.32, -5.03, -8.32, -72.07, -72.07, -1869.76;
  m.J_z = js_printed.transpose();
  m.contact_names = thesis_contact_names();
  m.param_names = object_param_names(5);
  m.input_names = {"f_e,x", "f_e,y", "f_a"};
  for (const auto& c : thesis_sensor_candidates()) m.sensor_names.push_back(c.name);
  return m;
}

ParamVector thesis_variation_1() { return params_mm({0, -102.0, -4.8, 1.5, -2.3, -3.2, 3.8, 1.2, 3.5, -4.9, 0, 6.0}); }

ParamVector thesis_variation_2() { return params_mm({0, -102.0, -5.7, 1.8, -2.3, -3.2, 5.7, 1.8, 2.3, -3.2, 0, 6.0}); }

}  // namespace flexgrip::blm

namespace flexgrip::blm {

std::vector<SensorCandidate> thesis_sensor_candidates() {
  const double force_sigma = std::sqrt(1e-3);
  return {
      {1, "slider_position", "m", 0.01, "slider position"},        {2, "link_force", "N", force_sigma, "left actuation link"},
      {3, "link_force", "N", force_sigma, "right actuation link"}, {4, "hinge_angle", "rad", 0.01, "left base"},
      {5, "hinge_angle", "rad", 0.01, "left distal joint"},        {6, "hinge_angle", "rad", 0.01, "right base"},
      {7, "hinge_angle", "rad", 0.01, "right distal joint"},       {8, "link_force", "N", force_sigma, "left coupler"},
      {9, "link_force", "N", force_sigma, "right coupler"},        {10, "palm_force", "N", force_sigma, "palm force"},
  };
}

std::vector<std::string> thesis_contact_names() { return {"left proximal", "left distal", "right proximal", "right distal", "palm"}; }

}  // namespace flexgrip::blm

#include "blm/thesis_tables.hpp"

namespace flexgrip::blm {

const std::vector<ThesisLambda1>& thesis_table_lambda1() {
  static const std::vector<ThesisLambda1> table{
      {{}, 16.07}, {{10}, 2.281}, {{2, 8, 10}, 0.0779}, {{8, 9, 10}, 0.0756}, {{5, 7, 10}, 0.582}};
  return table;
}

const ThesisControlOptimum& thesis_control_optimum() {
  static const ThesisControlOptimum optimum;
  return optimum;
}

const std::array<std::array<double, 6>, 3>& thesis_table_iii() {
  static const std::array<std::array<double, 6>, 3> table{
      {{17.0, 45.0, 8.0, 9.3, 42.3, 4.4}, {5.0, 31.0, 2.3, 2.4, 40.0, 1.1}, {11.6, 24.3, 5.5, 5.1, 36.6, 2.4}}};
  return table;
}

}  // namespace flexgrip::blm
