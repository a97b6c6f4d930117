# `cmake --install` puts the modules' static libraries and headers, a CMake package
# (find_package(flexgrip) with flexgrip::errors, ::blm, ::mesh, ::fem, ::reduction, ::viz,
# ::study) and a pkg-config file (flexgrip.pc) beside the binary. The app library stays inside:
# it is the command line's parsing and formatting. docs/interop.md has the commands.
include(CMakePackageConfigHelpers)

set(FLEXGRIP_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/flexgrip)
set_target_properties(flexgrip_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(flexgrip_suitesparse PROPERTIES EXPORT_NAME suitesparse)
install(TARGETS flexgrip_errors flexgrip_blm flexgrip_mesh flexgrip_fem flexgrip_reduction flexgrip_viz flexgrip_study
                flexgrip_warnings flexgrip_suitesparse
        EXPORT flexgripTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexgrip)
# The public headers: every module's, less the internal ones that include a private dependency
# (toml++ in the study's table reader, SUNDIALS' IDA in the reduction's integrator); the package
# test compiles every installed header with the package's flags alone (tests/install/check-package.sh).
foreach(module errors blm mesh fem reduction viz study)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/flexgrip FILES_MATCHING PATTERN "*.hpp"
          PATTERN "toml_section.hpp" EXCLUDE PATTERN "ida_solver.hpp" EXCLUDE PATTERN "data" EXCLUDE)
endforeach()
install(EXPORT flexgripTargets NAMESPACE flexgrip:: DESTINATION ${FLEXGRIP_PACKAGE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/flexgripConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/flexgripConfig.cmake
                              INSTALL_DESTINATION ${FLEXGRIP_PACKAGE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexgripConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexgripConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/flexgripConfigVersion.cmake
        DESTINATION ${FLEXGRIP_PACKAGE_DIR})

# pkg-config: the libraries in link order and, for static linking, what they need
set(FLEXGRIP_PC_LIBS_PRIVATE "")
foreach(lib ${SUITESPARSE_cholmod_LIBRARY} ${SUITESPARSE_klu_LIBRARY} ${SUITESPARSE_umfpack_LIBRARY} ${SUITESPARSE_amd_LIBRARY}
            ${SUITESPARSE_colamd_LIBRARY} ${SUITESPARSE_suitesparseconfig_LIBRARY})
  string(APPEND FLEXGRIP_PC_LIBS_PRIVATE " ${lib}")
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/flexgrip.pc.in ${CMAKE_CURRENT_BINARY_DIR}/flexgrip.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexgrip.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# A Debian package of all of the above (cpack -G DEB in the build tree): its Depends come from
# dpkg-shlibdeps on the binary, so it installs on a Debian 12 that has the runtime libraries.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME flexgrip)
set(CPACK_PACKAGE_VENDOR "flexgrip")
set(CPACK_PACKAGE_CONTACT "flexgrip developers <flexgrip@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "flexure-gripper design: hinge FEM, PRBM, bi-linear force model, sensor selection, control law")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# PLplot loads its PNG/SVG driver at run time (dpkg-shlibdeps cannot see it): the cairo driver
set(CPACK_DEBIAN_PACKAGE_DEPENDS "plplot-driver-cairo")
if(FLEXGRIP_HAVE_PYTHON)
  # the module is in the package (/usr/lib/python3/dist-packages/flexgrip); it needs these to import
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${CPACK_DEBIAN_PACKAGE_DEPENDS}, python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
endif()
# the documentation beside the binary: /usr/share/doc/flexgrip (the manual page points there)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
include(CPack)
