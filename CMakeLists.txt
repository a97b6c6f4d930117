cmake_minimum_required(VERSION 3.21)
project(flexgrip VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLEXGRIP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FLEXGRIP_BUILD_BENCH "Build the benchmarks" ON)
option(FLEXGRIP_FUZZ "Build only the libFuzzer targets of the parsers (needs clang; scripts/run-fuzzer.sh)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Python.cmake)

if(FLEXGRIP_FUZZ)
  add_subdirectory(errors)
  add_subdirectory(blm)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Library targets, in the order data flows through them. Each CMakeLists names the
# only project targets its module may link, so the include arrows can be read here.
add_subdirectory(errors)     # the error hierarchy (header only); every module may use it
add_subdirectory(blm)        # stands alone
add_subdirectory(mesh)       # stands alone
add_subdirectory(fem)        # mesh
add_subdirectory(reduction)  # fem, mesh, blm's model type
add_subdirectory(viz)        # plain data only
add_subdirectory(study)      # composes the modules: the study, its models and its stages
add_subdirectory(app)        # everything: the command line
if(FLEXGRIP_HAVE_PYTHON)
  add_subdirectory(python)   # the study library (its reader too) and the stages in Python
endif()
include(cmake/Package.cmake)  # the libraries, headers, CMake package and pkg-config file for other projects

if(FLEXGRIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLEXGRIP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
