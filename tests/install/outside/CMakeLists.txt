# A project outside flexgrip's tree that finds the installed package (tests/install/check-package.sh).
cmake_minimum_required(VERSION 3.21)
project(flexgrip_outside LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(flexgrip 0.1 REQUIRED)
add_executable(flexgrip-outside main.cpp)
target_link_libraries(flexgrip-outside PRIVATE flexgrip::fem flexgrip::blm flexgrip::study)
