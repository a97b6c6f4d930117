# The libFuzzer target of the study parser: built alone (FLEXGRIP_FUZZ=ON, clang) from the
# parser's sources and blm, with AddressSanitizer and UndefinedBehaviorSanitizer.
file(READ ${PROJECT_SOURCE_DIR}/app/data/default_study.toml FLEXGRIP_DEFAULT_STUDY)
configure_file(${PROJECT_SOURCE_DIR}/app/default_study.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/default_study.hpp @ONLY)
add_executable(fuzz_study
  fuzz_study.cpp
  ${PROJECT_SOURCE_DIR}/app/study.cpp
  ${PROJECT_SOURCE_DIR}/app/units.cpp
  ${PROJECT_SOURCE_DIR}/app/yaml_study.cpp
  ${PROJECT_SOURCE_DIR}/study/study.cpp
  ${PROJECT_SOURCE_DIR}/fem/material/prony.cpp
  ${PROJECT_SOURCE_DIR}/mesh/hinge_geometry.cpp)
target_include_directories(fuzz_study PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_options(fuzz_study PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
target_link_options(fuzz_study PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_study PRIVATE flexgrip::blm tomlplusplus::tomlplusplus yaml-cpp fmt::fmt Eigen3::Eigen)
