# A project that uses an installed libdjir through find_package (tests/install_test.sh).
cmake_minimum_required(VERSION 3.13)
project(djir_consumer C)
find_package(djir 0.1 REQUIRED)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE djir::djir)
