# study: the study as plain structs, the models built from it (material law, hinge models, the
# gripper's mechanism, the regenerated BLM, relaxed hinge stiffness) and each stage of
# `flexgrip run` as a function returning a result struct, and the calibration to measurements
# (Ceres Solver, in calibration.cpp only: its headers are heavy), and design sweeps (GSL's Sobol
# sequence) and optimisation (NLopt). Composes mesh, fem, reduction and blm;
# parses no file and prints nothing (app/ does both).
add_library(flexgrip_study
  study.cpp
  models.cpp
  stages.cpp
  solves.cpp
  calibration.cpp
  validation.cpp
  sweep.cpp
  optimize.cpp)
add_library(flexgrip::study ALIAS flexgrip_study)
target_include_directories(flexgrip_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_study PROPERTIES EXPORT_NAME study)
target_link_libraries(flexgrip_study
  PUBLIC flexgrip::blm flexgrip::mesh flexgrip::fem flexgrip::reduction flexgrip::errors
  PRIVATE fmt::fmt Ceres::ceres GSL::gsl NLopt::nlopt flexgrip::warnings)
