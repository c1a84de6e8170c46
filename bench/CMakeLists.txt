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

# The batch kernels' throughput (bench/batch/bench_batch.cpp): the delta's inverse_kinematics and
# inverse_dynamics_task over 1024 states, scalar against SIMD lanes. Each binary compiles the
# delta's C ABI itself, with the binary's own flags (not mechgen_kernels, whose objects are
# portable): mechgen_bench_batch for the machine's vector ISA, MECHGEN_BENCH_BATCH_FLAGS, when
# the compiler accepts them (it skips itself at run time on a CPU without AVX2 and FMA),
# mechgen_bench_batch_avx512 with -march=x86-64-v4 (skipped without AVX-512), and
# mechgen_bench_batch_portable with the default flags. -ffp-contract=off in both: with FMA
# instructions available GCC may contract a*b+c in the scalar code and not in the vector code
# (or the other way), and the binary checks the two bit for bit before timing.
if("prismatic_delta" IN_LIST MECHGEN_BENCH_MODELS)
  set(MECHGEN_BENCH_BATCH_FLAGS "-march=x86-64-v3" CACHE STRING
      "Flags of mechgen_bench_batch, the batch kernels' benchmark for the machine's vector ISA")
  separate_arguments(batch_flags UNIX_COMMAND "${MECHGEN_BENCH_BATCH_FLAGS}")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("${MECHGEN_BENCH_BATCH_FLAGS}" MECHGEN_BENCH_BATCH_FLAGS_ACCEPTED)
  function(mechgen_batch_bench name flags)
    # not in `all` (the test build): scripts/bench/report.sh builds them by name; the runtime
    # code they time is tested by test_batch_simd* with the same flags
    add_executable(${name} EXCLUDE_FROM_ALL batch/bench_batch.cpp ${MECHGEN_GENERATED_DIR}/prismatic_delta/mechgen_prismatic_delta.cpp)
    target_include_directories(${name} PRIVATE ${MECHGEN_GENERATED_DIR} ${MECHGEN_GENERATED_DIR}/prismatic_delta)
    target_link_libraries(${name} PRIVATE benchmark::benchmark mechgen_runtime)
    target_compile_options(${name} PRIVATE ${flags} -ffp-contract=off)
    string(REPLACE ";" " " flag_text "${flags}")
    target_compile_definitions(${name} PRIVATE "MECHGEN_BENCH_BATCH_FLAGS=\"${flag_text} -ffp-contract=off\"")
  endfunction()
  mechgen_batch_bench(mechgen_bench_batch_portable "")
  if(MECHGEN_BENCH_BATCH_FLAGS_ACCEPTED)
    mechgen_batch_bench(mechgen_bench_batch "${batch_flags}")
  else()
    message(STATUS "mechgen_bench_batch: the compiler does not accept ${MECHGEN_BENCH_BATCH_FLAGS}; not built")
  endif()
  # and for AVX-512 (x86-64-v4: 8 double / 16 float lanes), which skips itself on a CPU without it
  check_cxx_compiler_flag("-march=x86-64-v4" MECHGEN_BENCH_BATCH_AVX512_ACCEPTED)
  if(MECHGEN_BENCH_BATCH_AVX512_ACCEPTED)
    mechgen_batch_bench(mechgen_bench_batch_avx512 "-march=x86-64-v4")
  endif()
endif()
