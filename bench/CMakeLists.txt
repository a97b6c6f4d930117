find_package(benchmark REQUIRED)
add_executable(bench_blm bench_blm.cpp)
target_link_libraries(bench_blm PRIVATE flexgrip::blm benchmark::benchmark flexgrip::warnings)
