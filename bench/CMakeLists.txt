# Google Benchmark: every model's emitted kernels (double and float) side by side with the
# reference (tests/reference), hand-written closed forms (bench/handwritten) and a generic numeric
# path (bench/generic), in one binary, mechgen_bench. scripts/bench/report.sh runs it and writes
# docs/performance.md.
#
# A model takes part when generated/<model>/ exists (MECHGEN_MODELS, from generator/) and
# bench/<model>/bench_<model>.cpp exists (with bench/<model>/bench_<model>_*.cpp beside it, if any):
# adding a model is adding that folder.
find_package(benchmark REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

set(MECHGEN_BENCH_SOURCES main.cpp support/harness_baseline.cpp)
set(MECHGEN_BENCH_MODELS "")
foreach(model ${MECHGEN_MODELS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${model}/bench_${model}.cpp)
    file(GLOB more RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${model}/bench_${model}_*.cpp)
    list(APPEND MECHGEN_BENCH_SOURCES ${model}/bench_${model}.cpp ${more})
    list(APPEND MECHGEN_BENCH_MODELS ${model})
  endif()
endforeach()

# The SymPy peer (bench/sympy, written by its script) in its own translation unit, C99.
if("prismatic_delta" IN_LIST MECHGEN_BENCH_MODELS)
  list(APPEND MECHGEN_BENCH_SOURCES sympy/prismatic_delta_sympy.c)
endif()

add_executable(mechgen_bench ${MECHGEN_BENCH_SOURCES})
target_include_directories(mechgen_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/handwritten ${PROJECT_SOURCE_DIR}/tests/reference)
target_link_libraries(mechgen_bench PRIVATE benchmark::benchmark Eigen3::Eigen mechgen_kernels mechgen_references)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
string(REPLACE ";" "," bench_models "${MECHGEN_BENCH_MODELS}")
set(bench_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} (${CMAKE_BUILD_TYPE})")
string(STRIP "${bench_flags}" bench_flags)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bench_config.hpp CONTENT [=[
// How mechgen_bench was built (written by bench/CMakeLists.txt).
#pragma once
#define MECHGEN_BENCH_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
#define MECHGEN_BENCH_CXX_FLAGS "${bench_flags}"
#define MECHGEN_BENCH_MODELS "${bench_models}"
]=])
target_include_directories(mechgen_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
