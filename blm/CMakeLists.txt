# blm: bi-linear force model, Kalman estimator, control law, sensor selection.
# Stands alone: links no other flexgrip module.
add_library(flexgrip_blm
  blm_model.cpp
  thesis_dataset.cpp
  kalman.cpp
  force_estimate.cpp
  confidence.cpp
  control_law.cpp
  feasible_region.cpp
  sensor_selection.cpp)
add_library(flexgrip::blm ALIAS flexgrip_blm)
target_include_directories(flexgrip_blm PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_blm PROPERTIES EXPORT_NAME blm)
target_link_libraries(flexgrip_blm
  PUBLIC Eigen3::Eigen flexgrip::errors
  PRIVATE Boost::headers OpenMP::OpenMP_CXX flexgrip::warnings)
