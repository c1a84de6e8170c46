# mechgen: model files → GiNaC derivation → optimised, emitted C++ kernels.
cmake_minimum_required(VERSION 3.18)
project(mechgen VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# A project that takes mechgen in with add_subdirectory gets the generator and the runtime, not
# mechgen's tests and benchmarks (PROJECT_IS_TOP_LEVEL needs CMake 3.21; this compares the folders).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MECHGEN_IS_TOP_LEVEL ON)
else()
  set(MECHGEN_IS_TOP_LEVEL OFF)
endif()
option(MECHGEN_TESTS "Build the test suite" ${MECHGEN_IS_TOP_LEVEL})
option(MECHGEN_BENCHMARKS "Build the benchmarks" ${MECHGEN_IS_TOP_LEVEL})
option(MECHGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Werror)
if(MECHGEN_SANITIZE)
  # -g1 (line tables: the sanitizers' stack traces keep file:line) after the build type's -g:
  # full debug information about doubled the compile time of the Eigen-heavy tests.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
  # every executable carries the leak suppressions for CLN's static caches
  link_libraries($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:mechgen_lsan_suppressions>)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(yaml-cpp REQUIRED)

# The header-only runtime the emitted kernels include (<mechgen/...>).
add_library(mechgen_runtime INTERFACE)
target_include_directories(mechgen_runtime INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime>
                                                     $<INSTALL_INTERFACE:include>)
set_target_properties(mechgen_runtime PROPERTIES EXPORT_NAME runtime)
add_library(mechgen::runtime ALIAS mechgen_runtime)

if(MECHGEN_SANITIZE)
  add_library(mechgen_lsan_suppressions OBJECT tests/support/lsan_suppressions.cpp)
endif()

add_subdirectory(calibration)
add_subdirectory(generator)
add_subdirectory(reproduce)

# mechgen_add_model() for this tree and for add_subdirectory users (cmake/mechgen_add_model.cmake),
# and the install rules of the package find_package(mechgen) finds (cmake/install.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/mechgen_add_model.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/install.cmake)

if(MECHGEN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MECHGEN_BENCHMARKS)
  add_subdirectory(bench)
endif()
