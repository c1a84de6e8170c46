# Host half of the embedded test (host compiler): builds mechgen_embedded_host, which links the same
# generated mechgen_<model>.cpp files as the QEMU image, writes the image's input tables and
# computes the host double reference. Driven by scripts/embedded/run_embedded_tests.sh.
#
#   cmake -S tests/embedded/host -B build/embedded/host -DMECHGEN_REPO_ROOT=<repo> \
#         -DMECHGEN_MODELS="prismatic_delta;capaman"
cmake_minimum_required(VERSION 3.18)
project(mechgen_embedded_host C CXX)

include(${CMAKE_CURRENT_LIST_DIR}/../cmake/MechgenEmbedded.cmake)
set(MECHGEN_REPO_ROOT "${MECHGEN_EMBEDDED_DIR}/../.." CACHE PATH "repository with generated/ and runtime/")
get_filename_component(MECHGEN_REPO_ROOT "${MECHGEN_REPO_ROOT}" ABSOLUTE)
set(MECHGEN_MODELS "" CACHE STRING "models = folders of generated/ (empty: all)")
mechgen_embedded_resolve_models("${MECHGEN_REPO_ROOT}")
mechgen_embedded_generate_registry("${CMAKE_CURRENT_BINARY_DIR}/registry" registry_sources)

set(model_sources "")
foreach(m IN LISTS MECHGEN_MODELS)
  list(APPEND model_sources "${MECHGEN_REPO_ROOT}/generated/${m}/mechgen_${m}.cpp")
endforeach()

add_executable(mechgen_embedded_host mechgen_embedded_host.cpp ${registry_sources} ${model_sources})
target_include_directories(mechgen_embedded_host PRIVATE
  "${MECHGEN_EMBEDDED_DIR}/harness" "${MECHGEN_REPO_ROOT}/runtime" "${MECHGEN_REPO_ROOT}/generated")
set_target_properties(mechgen_embedded_host PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
# The reference is the plain double result: no fast-math, no FMA contraction, so that the target's
# double kernels (soft-float, always exactly rounded) can be compared bit for bit where the
# expression order is the same.
target_compile_options(mechgen_embedded_host PRIVATE -O2 -ffp-contract=off -Wall -Wextra)
