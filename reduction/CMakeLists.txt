# reduction: FEM results to hinge models and the gripper's PRBM. Links fem, mesh and blm.
add_library(flexgrip_reduction
  table_hinge_model.cpp
  hinge_model.cpp
  planar_mechanism.cpp
  continuum_gripper.cpp
  continuum_deck.cpp
  model_limits.cpp
  mechanism_description.cpp
  thesis_gripper.cpp
  blm_validation.cpp
  pull_out.cpp
  viscoelastic_hinge.cpp
  gripper_hold.cpp
  ida_solver.cpp)
add_library(flexgrip::reduction ALIAS flexgrip_reduction)
target_include_directories(flexgrip_reduction PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_reduction PROPERTIES EXPORT_NAME reduction)
target_link_libraries(flexgrip_reduction
  PUBLIC flexgrip::fem flexgrip::mesh flexgrip::blm flexgrip::errors
  PRIVATE SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
          SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared SuiteSparse::all
          fmt::fmt flexgrip::warnings)
