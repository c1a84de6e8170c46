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
# Kernels only: the runtime headers and the committed kernels of generated/ (targets
# mechgen::<model> and mechgen::<model>_c), and mechgen_add_model() on sources generated on the
# host — without the generator, so without GiNaC and yaml-cpp. What a firmware cross build takes
# (examples/firmware/); the default when cross-compiling.
if(CMAKE_CROSSCOMPILING)
  set(MECHGEN_KERNELS_ONLY_DEFAULT ON)
else()
  set(MECHGEN_KERNELS_ONLY_DEFAULT OFF)
endif()
option(MECHGEN_KERNELS_ONLY "Only the runtime and the kernels: no generator, no GiNaC, no yaml-cpp"
       ${MECHGEN_KERNELS_ONLY_DEFAULT})
if(MECHGEN_KERNELS_ONLY)
  set(MECHGEN_TESTS_DEFAULT OFF)
else()
  set(MECHGEN_TESTS_DEFAULT ${MECHGEN_IS_TOP_LEVEL})
endif()
option(MECHGEN_TESTS "Build the test suite" ${MECHGEN_TESTS_DEFAULT})
option(MECHGEN_BENCHMARKS "Build the benchmarks" ${MECHGEN_TESTS_DEFAULT})
option(MECHGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(MECHGEN_KERNELS_ONLY AND (MECHGEN_TESTS OR MECHGEN_BENCHMARKS OR MECHGEN_SANITIZE))
  message(FATAL_ERROR "MECHGEN_KERNELS_ONLY builds no tests, benchmarks or sanitizer build: "
                      "turn MECHGEN_TESTS, MECHGEN_BENCHMARKS and MECHGEN_SANITIZE off")
endif()

add_compile_options(-Wall -Wextra -Werror)
if(MECHGEN_SANITIZE)
  # -g1 (line tables: the sanitizers' stack traces keep file:line) after the build type's -g:
  # full debug information about doubled the compile time of the Eigen-heavy tests.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
  # every executable carries the leak suppressions for CLN's static caches
  link_libraries($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:mechgen_lsan_suppressions>)
endif()

# The header-only runtime the emitted kernels include (<mechgen/...>).
add_library(mechgen_runtime INTERFACE)
target_include_directories(mechgen_runtime INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime>
                                                     $<INSTALL_INTERFACE:include>)
set_target_properties(mechgen_runtime PROPERTIES EXPORT_NAME runtime)
add_library(mechgen::runtime ALIAS mechgen_runtime)

if(MECHGEN_SANITIZE)
  add_library(mechgen_lsan_suppressions OBJECT tests/support/lsan_suppressions.cpp)
endif()

# mechgen_add_model() for this tree and for add_subdirectory users (cmake/mechgen_add_model.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/mechgen_add_model.cmake)

if(MECHGEN_KERNELS_ONLY)
  include(${PROJECT_SOURCE_DIR}/cmake/committed_kernels.cmake)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(yaml-cpp REQUIRED)

add_subdirectory(calibration)
add_subdirectory(generator)
add_subdirectory(reproduce)
include(${PROJECT_SOURCE_DIR}/cmake/committed_kernels.cmake)

# The install rules of the package find_package(mechgen) finds (cmake/install.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/install.cmake)

if(MECHGEN_TESTS OR MECHGEN_BENCHMARKS)
  add_subdirectory(tests/reference)
endif()
if(MECHGEN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MECHGEN_BENCHMARKS)
  add_subdirectory(bench)
endif()
