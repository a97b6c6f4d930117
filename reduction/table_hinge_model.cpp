#include "reduction/table_hinge_model.hpp"
#include "errors/errors.hpp"

#include <cmath>
#include <stdexcept>

namespace flexgrip::reduction {

std::vector<TableHingeModel> thesis_table_vi_models() {
  const auto k = mesh::thesis_table_vi_stiffness();
  std::vector<TableHingeModel> out;
  for (std::size_t i = 0; i < k.size(); ++i) out.push_back({static_cast<int>(i) + 1, k[i]});
  return out;
}

ModulusFit fit_modulus(const std::vector<mesh::HingeGeometry>& hinges, const std::vector<TableHingeModel>& models) {
  if (hinges.size() != models.size() || hinges.empty())
    throw flexgrip::InputError("hinges: " + std::to_string(hinges.size()) + " geometries for " + std::to_string(models.size()) +
                               " stiffnesses is not valid; expected equal, non-zero counts");
  // K_i = E g_i with g_i = h t³/(12 L); minimise Σ (E g_i/K_i − 1)²  ⇒  E = Σ r_i / Σ r_i², r_i = g_i/K_i
  double sr = 0.0, srr = 0.0;
  for (std::size_t i = 0; i < hinges.size(); ++i) {
    const double r = hinges[i].formula_stiffness(1.0) / models[i].stiffness;
    sr += r;
    srr += r * r;
  }
  ModulusFit fit;
  fit.youngs_modulus = sr / srr;
  for (std::size_t i = 0; i < hinges.size(); ++i)
    fit.max_relative_error =
        std::max(fit.max_relative_error, std::abs(hinges[i].formula_stiffness(fit.youngs_modulus) / models[i].stiffness - 1.0));
  return fit;
}

}  // namespace flexgrip::reduction
