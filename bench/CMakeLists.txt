find_package(benchmark REQUIRED)
add_executable(bench_blm bench_blm.cpp)
target_link_libraries(bench_blm PRIVATE flexgrip::blm benchmark::benchmark flexgrip::warnings)

add_executable(bench_fem bench_fem.cpp)
target_link_libraries(bench_fem PRIVATE flexgrip::fem fmt::fmt flexgrip::warnings)

add_executable(bench_prbm bench_prbm.cpp)
target_link_libraries(bench_prbm PRIVATE flexgrip::study fmt::fmt flexgrip::warnings)

add_executable(bench_viz bench_viz.cpp)
target_link_libraries(bench_viz PRIVATE flexgrip::viz fmt::fmt flexgrip::warnings)

add_executable(bench_creep bench_creep.cpp)
target_link_libraries(bench_creep PRIVATE flexgrip::reduction fmt::fmt flexgrip::warnings)

add_executable(bench_examples bench_examples.cpp)
target_link_libraries(bench_examples PRIVATE flexgrip::app fmt::fmt flexgrip::warnings)

add_executable(bench_calibrate bench_calibrate.cpp)
target_link_libraries(bench_calibrate PRIVATE flexgrip::study fmt::fmt flexgrip::warnings)

add_executable(bench_sweep bench_sweep.cpp)
target_link_libraries(bench_sweep PRIVATE fmt::fmt nlohmann_json::nlohmann_json flexgrip::warnings)
target_compile_definitions(bench_sweep PRIVATE FLEXGRIP_EXE="$<TARGET_FILE:flexgrip>")
add_dependencies(bench_sweep flexgrip)

find_package(BLAS REQUIRED)
add_executable(bench_flops bench_flops.cpp)
target_link_libraries(bench_flops PRIVATE flexgrip::fem SuiteSparse::all BLAS::BLAS fmt::fmt flexgrip::warnings)

add_executable(bench_ccx bench_ccx.cpp)
target_link_libraries(bench_ccx PRIVATE flexgrip::fem flexgrip::mesh fmt::fmt flexgrip::warnings)

add_executable(bench_optimize bench_optimize.cpp)
target_link_libraries(bench_optimize PRIVATE fmt::fmt nlohmann_json::nlohmann_json flexgrip::warnings)
target_compile_definitions(bench_optimize PRIVATE FLEXGRIP_EXE="$<TARGET_FILE:flexgrip>")
add_dependencies(bench_optimize flexgrip)

add_executable(bench_case_study bench_case_study.cpp)
target_link_libraries(bench_case_study PRIVATE flexgrip::study fmt::fmt flexgrip::warnings)
target_compile_definitions(bench_case_study PRIVATE FLEXGRIP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_continuum bench_continuum.cpp)
target_link_libraries(bench_continuum PRIVATE flexgrip::study fmt::fmt flexgrip::warnings)
add_executable(bench_tolerance bench_tolerance.cpp)
target_link_libraries(bench_tolerance PRIVATE flexgrip::study fmt::fmt flexgrip::warnings)
