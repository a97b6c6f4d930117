# Every dependency comes from a Debian 12 package (scripts/install-deps.sh); nothing is
# downloaded at configure time.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(CGAL REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot plplot-c++)

# SuiteSparse 5.12 ships no CMake package: locate its libraries directly.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod klu umfpack amd colamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
endforeach()
add_library(flexgrip_suitesparse INTERFACE)
target_include_directories(flexgrip_suitesparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(flexgrip_suitesparse INTERFACE
  ${SUITESPARSE_cholmod_LIBRARY} ${SUITESPARSE_klu_LIBRARY} ${SUITESPARSE_umfpack_LIBRARY}
  ${SUITESPARSE_amd_LIBRARY} ${SUITESPARSE_colamd_LIBRARY} ${SUITESPARSE_suitesparseconfig_LIBRARY})
add_library(SuiteSparse::all ALIAS flexgrip_suitesparse)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)      # SHA-256 of stage inputs, base64 of report figures
pkg_check_modules(CMARK_GFM REQUIRED IMPORTED_TARGET libcmark-gfm)  # Markdown → HTML for report.html
find_library(CMARK_GFM_EXTENSIONS_LIBRARY cmark-gfm-extensions REQUIRED)  # its table extension
find_package(yaml-cpp REQUIRED)  # studies written in YAML
find_package(Ceres 2.1 REQUIRED)  # bounded nonlinear least squares (flexgrip calibrate)
find_package(GSL 2.7 REQUIRED)  # Sobol sequence and the normal quantile (flexgrip sweep)
find_package(NLopt 2.7 REQUIRED)  # SLSQP, MMA, COBYLA (flexgrip optimize)
# flexgrip sweep spreads its cases over MPI ranks when built with MPI (OpenMPI from Debian);
# without it, on threads
option(FLEXGRIP_MPI "build flexgrip sweep with MPI (needs an MPI C++ library)" ON)
if(FLEXGRIP_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
