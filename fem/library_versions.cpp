#include "fem/library_versions.hpp"

#include <SuiteSparse_config.h>
#include <cholmod.h>
#include <klu.h>
#include <sundials/sundials_config.h>
#include <Eigen/Core>

#include <dlfcn.h>
#include <fmt/format.h>

namespace flexgrip::fem {

std::vector<std::pair<std::string, std::string>> library_versions() {
  std::vector<std::pair<std::string, std::string>> v{
      {"Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"SUNDIALS", SUNDIALS_VERSION},
      {"SuiteSparse", fmt::format("{}.{}.{}", SUITESPARSE_MAIN_VERSION, SUITESPARSE_SUB_VERSION, SUITESPARSE_SUBSUB_VERSION)},
      {"CHOLMOD", fmt::format("{}.{}.{}", CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION)},
      {"KLU", fmt::format("{}.{}.{}", KLU_MAIN_VERSION, KLU_SUB_VERSION, KLU_SUBSUB_VERSION)}};
  // the BLAS behind CHOLMOD, at run time (Debian's alternatives decide which one is loaded)
  using Config = char* (*)();
  if (auto* f = reinterpret_cast<Config>(::dlsym(RTLD_DEFAULT, "openblas_get_config")))
    v.emplace_back("BLAS", f());
  else
    v.emplace_back("BLAS", "reference or other (no openblas_get_config)");
  return v;
}

}  // namespace flexgrip::fem
