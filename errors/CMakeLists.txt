# errors: the one error hierarchy every module throws (header only). Links nothing.
add_library(flexgrip_errors INTERFACE)
add_library(flexgrip::errors ALIAS flexgrip_errors)
target_include_directories(flexgrip_errors INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/flexgrip>)
set_target_properties(flexgrip_errors PROPERTIES EXPORT_NAME errors)
