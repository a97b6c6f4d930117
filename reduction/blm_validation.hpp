#pragma once
/// @file The thesis's Fig. 11 study: the linear and bi-linear force models against the
/// nonlinear PRBM for sampled objects and actuator forces.

#include "blm/blm_model.hpp"
#include "reduction/planar_mechanism.hpp"

#include <cstdint>
#include <vector>

namespace flexgrip::reduction {

struct ComparisonSample {
  blm::ParamVector x;
  blm::InputVector u;
  blm::ForceVector prbm;      ///< nonlinear PRBM, n_c, N (zero when it did not converge)
  blm::ForceVector linear;    ///< f̄ + J_f Δx + L_f Δu, n_c, N
  blm::ForceVector bilinear;  ///< + H_f Δf_a Δx, n_c, N
  bool converged = false;
  bool all_contacts = false;  ///< the PRBM keeps every contact closed
};

/// Error statistics of one contact over the samples that keep all five contacts, relative to
/// the contact's nominal force f̄_i (relative to each sample's own force the error is unbounded as
/// a contact approaches opening, the case the thesis excludes from its Fig. 11).
struct ContactErrors {
  double mean_linear = 0.0, p90_linear = 0.0, max_linear = 0.0;  ///< |f_PRBM − f̂| / f̄_i
  double mean_bilinear = 0.0, p90_bilinear = 0.0, max_bilinear = 0.0;
  double max_bilinear_abs = 0.0;  ///< N
};

struct BlmComparison {
  std::vector<ComparisonSample> samples;
  std::vector<ContactErrors> errors;  ///< per contact
  int kept_all = 0;                   ///< samples with every contact closed
  int lost_contact = 0;               ///< samples where the PRBM opened a contact (counted apart)
  int failed = 0;                     ///< samples without a PRBM equilibrium
};

struct ComparisonOptions {
  int samples = 180;
  double sigma = 1e-3;         ///< m, every object parameter (when `sigmas` is empty)
  std::vector<double> sigmas;  ///< m, per object parameter: the study's prior (empty: `sigma` for all)
  double actuator_min = 12.0;  ///< N (60 % of ū's 20 N, as the thesis's validation)
  double actuator_max = 24.0;  ///< N (120 %)
  std::uint64_t seed = 1;
};

/// Draws objects x ~ N(x̄, σ²) and f_a ~ U(min, max), solves the PRBM for each (warm-started
/// from `nominal`), and compares with `model`.
[[nodiscard]] BlmComparison compare_blm_with_prbm(const Mechanism& m, const blm::BlmModel& model, const Equilibrium& nominal,
                                                  const ComparisonOptions& options = {});

}  // namespace flexgrip::reduction
