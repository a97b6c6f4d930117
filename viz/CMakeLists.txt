# viz: images and plots from plain data. Links no other flexgrip module.
add_library(flexgrip_viz
  colormap.cpp
  png_image.cpp
  renderer.cpp
  plot.cpp
  schematic.cpp
  library_versions.cpp)
add_library(flexgrip::viz ALIAS flexgrip_viz)
target_include_directories(flexgrip_viz PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_viz PROPERTIES EXPORT_NAME viz)
target_link_libraries(flexgrip_viz
  PUBLIC Eigen3::Eigen flexgrip::errors
  PRIVATE PNG::PNG PkgConfig::OSMESA PkgConfig::PLPLOT fmt::fmt flexgrip::warnings)
