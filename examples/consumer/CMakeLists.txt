# A project that uses an installed mechgen: find_package + mechgen_add_model on a model of its
# own. Built by ctest (tests/consumer.cmake) against `cmake --install` of the build under test.
cmake_minimum_required(VERSION 3.18)
project(mechgen_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mechgen 0.1 REQUIRED)

# consumer_3rpr (C++ kernels, header-only) and consumer_3rpr_c (the C ABI, static).
mechgen_add_model(consumer_3rpr MODEL consumer_3rpr.yaml C_PREFIX acme)

add_executable(consumer main.cpp inverse.cpp check.cpp)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
target_link_libraries(consumer PRIVATE consumer_3rpr consumer_3rpr_c)
