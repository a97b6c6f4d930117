# mesh: parametric flexure geometry and meshes, plain data. Links no other flexgrip module.
add_library(flexgrip_mesh
  hinge_geometry.cpp
  tri_mesh.cpp
  strip_mesher.cpp
  tfch_profile.cpp
  mesh_io.cpp
  tet_mesh.cpp
  tfch_solid.cpp
  mirror_symmetry.cpp
  library_versions.cpp)
add_library(flexgrip::mesh ALIAS flexgrip_mesh)
target_include_directories(flexgrip_mesh PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_mesh PROPERTIES EXPORT_NAME mesh)
target_link_libraries(flexgrip_mesh PUBLIC Eigen3::Eigen flexgrip::errors PRIVATE CGAL::CGAL flexgrip::warnings)
