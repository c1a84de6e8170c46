# Bare-metal half of the embedded test: cross-compiles the generated kernels for a Cortex-M4F and
# builds
#   mechgen_qemu.elf                the test image for QEMU's mps2-an386 (target/runner.c): runs
#                                   every kernel of every model, double and float, on the host
#                                   program's input rows and prints the results over semihosting;
#   kernels_only_<model>_<f|d>.elf  "kernels-only" images: minimal startup + the model's translation
#                                   unit + a table that keeps its float (or double) kernels, linked
#                                   with --gc-sections, for the size/symbol/stack/cycle checks;
#   kernel_fns_<model>_<f|d>.elf    the same for the C++ kernel functions themselves (templates
#                                   instantiated for float/double), without the C ABI wrappers;
#   kernels_only_baseline.elf       the same startup with no kernels (the size baseline);
#   embedded_manifest.json          what was built where, for scripts/embedded/*.py.
# Standalone project (its own toolchain); scripts/embedded/run_embedded_tests.sh drives it:
#
#   cmake -S tests/embedded -B build/embedded/target \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake \
#         -DMECHGEN_REPO_ROOT=<repo> -DMECHGEN_MODELS="prismatic_delta;capaman" \
#         -DMECHGEN_EMBEDDED_INPUTS=build/embedded/inputs.c
#
# Nothing here names a model or a kernel: models = MECHGEN_MODELS (folders of generated/), kernels
# = each header's X-macro MECHGEN_<MODEL>_KERNELS, expanded by the C preprocessor.
cmake_minimum_required(VERSION 3.18)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE "${CMAKE_CURRENT_LIST_DIR}/../../cmake/toolchain-arm-none-eabi.cmake")
endif()
project(mechgen_embedded C CXX)

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" OR NOT CMAKE_C_COMPILER MATCHES "arm-none-eabi")
  message(FATAL_ERROR "tests/embedded is a cross project: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_LIST_DIR}/../../cmake/toolchain-arm-none-eabi.cmake")
endif()

include(${CMAKE_CURRENT_LIST_DIR}/cmake/MechgenEmbedded.cmake)
set(MECHGEN_REPO_ROOT "${CMAKE_CURRENT_LIST_DIR}/../.." CACHE PATH "repository with generated/ and runtime/")
get_filename_component(MECHGEN_REPO_ROOT "${MECHGEN_REPO_ROOT}" ABSOLUTE)
set(MECHGEN_MODELS "" CACHE STRING "models = folders of generated/ (empty: all)")
set(MECHGEN_EMBEDDED_INPUTS "" CACHE FILEPATH "input tables written by mechgen_embedded_host (empty: none)")
set(MECHGEN_EMBEDDED_EXTRA_FLAGS "" CACHE STRING "extra compile flags for the kernels (e.g. -fno-math-errno)")
mechgen_embedded_resolve_models("${MECHGEN_REPO_ROOT}")
message(STATUS "mechgen embedded: models: ${MECHGEN_MODELS}")

# ---- flags --------------------------------------------------------------------------------------
# The firmware profile the kernels must build clean under (C in C99, C++ in C++17).
set(MECHGEN_EMBEDDED_COMMON_FLAGS
  -Os -ffunction-sections -fdata-sections
  -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
set(MECHGEN_EMBEDDED_CXX_FLAGS -fno-exceptions -fno-rtti)
separate_arguments(extra_flags UNIX_COMMAND "${MECHGEN_EMBEDDED_EXTRA_FLAGS}")

function(mechgen_embedded_flags target)
  target_compile_options(${target} PRIVATE ${MECHGEN_EMBEDDED_COMMON_FLAGS}
    $<$<COMPILE_LANGUAGE:CXX>:${MECHGEN_EMBEDDED_CXX_FLAGS}> ${extra_flags})
  set_target_properties(${target} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_include_directories(${target} PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}/harness" "${CMAKE_CURRENT_SOURCE_DIR}/board"
    "${MECHGEN_REPO_ROOT}/runtime" "${MECHGEN_REPO_ROOT}/generated")
endfunction()

set(LINKER_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/board/mps2_an386.ld")
function(mechgen_embedded_link target)
  target_link_options(${target} PRIVATE
    -T "${LINKER_SCRIPT}" "-Wl,-Map=$<TARGET_FILE:${target}>.map" -Wl,--gc-sections)
  set_target_properties(${target} PROPERTIES LINK_DEPENDS "${LINKER_SCRIPT}")
endfunction()

# ---- board support (startup, semihosting) ---------------------------------------------------------
add_library(mechgen_board OBJECT board/startup.c board/semihost.c)
mechgen_embedded_flags(mechgen_board)

# ---- the generated kernels, one object library per model ----------------------------------------
# -fstack-usage / -fcallgraph-info=su leave <obj>.su / <obj>.ci next to the object files: each
# function's own frame, read by scripts/embedded/measure_kernels.py.
foreach(m IN LISTS MECHGEN_MODELS)
  mechgen_embedded_model_info("${MECHGEN_REPO_ROOT}" "${m}")  # prefix, namespace, --bake
  # a large model's C ABI is split into <prefix>_<model>_part<N>.cpp (docs/architecture.md)
  file(GLOB parts "${MECHGEN_REPO_ROOT}/generated/${m}/${MECHGEN_${m}_C_PREFIX}_${m}_part*.cpp")
  add_library(mechgen_model_${m} OBJECT
              "${MECHGEN_REPO_ROOT}/generated/${m}/${MECHGEN_${m}_C_PREFIX}_${m}.cpp" ${parts})
  mechgen_embedded_flags(mechgen_model_${m})
  target_compile_options(mechgen_model_${m} PRIVATE -fstack-usage -fcallgraph-info=su)
endforeach()

# ---- (a) the QEMU test image --------------------------------------------------------------------
mechgen_embedded_generate_registry("${CMAKE_CURRENT_BINARY_DIR}/registry" registry_sources)
if(MECHGEN_EMBEDDED_INPUTS)
  get_filename_component(inputs_source "${MECHGEN_EMBEDDED_INPUTS}" ABSOLUTE)
else()
  set(inputs_source "${CMAKE_CURRENT_SOURCE_DIR}/harness/empty_inputs.c")
endif()
set(model_objects "")
foreach(m IN LISTS MECHGEN_MODELS)
  list(APPEND model_objects $<TARGET_OBJECTS:mechgen_model_${m}>)
endforeach()
add_executable(mechgen_qemu.elf target/runner.c ${registry_sources} "${inputs_source}"
               $<TARGET_OBJECTS:mechgen_board> ${model_objects})
mechgen_embedded_flags(mechgen_qemu.elf)
mechgen_embedded_link(mechgen_qemu.elf)

# ---- (b) kernels-only images ---------------------------------------------------------------------
# mechgen_embedded_add_kernels_only_image(<name> [SOURCES src...] [OBJECTS objlib...]): minimal
# startup + the given translation units, linked with --gc-sections. Only what the sources keep
# alive survives (a section .mechgen_keep, or an explicit reference), so the image's symbols are
# exactly what those kernels need: that is what the symbol check inspects.
function(mechgen_embedded_add_kernels_only_image name)
  cmake_parse_arguments(A "" "" "SOURCES;OBJECTS" ${ARGN})
  set(objs "")
  foreach(o IN LISTS A_OBJECTS)
    list(APPEND objs $<TARGET_OBJECTS:${o}>)
  endforeach()
  add_executable(${name} target/kernels_only_main.c ${A_SOURCES} $<TARGET_OBJECTS:mechgen_board> ${objs})
  mechgen_embedded_flags(${name})
  mechgen_embedded_link(${name})
endfunction()

# (c) kernel-function images kernel_fns_<model>_<f|d>.elf: the same, but what they keep is the
# C++ kernel functions themselves (each template instantiated for float or double, its address
# taken by the .mechgen_keep table of target/keep_functions.cpp.in), without the flat C ABI
# wrappers that copy the arrays in and out: what firmware calling the C++ header directly pays.
mechgen_embedded_add_kernels_only_image(kernels_only_baseline.elf)
set(manifest_models "")
foreach(MODEL IN LISTS MECHGEN_MODELS)
  string(TOUPPER "${MODEL}" MODEL_UPPER)
  set(C_PREFIX "${MECHGEN_${MODEL}_C_PREFIX}")
  set(C_PREFIX_UPPER "${MECHGEN_${MODEL}_C_PREFIX_UPPER}")
  set(CXX_NAMESPACE "${MECHGEN_${MODEL}_NAMESPACE}")
  if(MECHGEN_${MODEL}_BAKED)
    set(PARAMS_ARG "")
    set(baked true)
  else()
    set(PARAMS_ARG "const ns::Params<S>&, ")
    set(baked false)
  endif()
  set(images "")
  set(fn_images "")
  set(fn_objdirs "")
  foreach(SUFFIX f d)
    if(SUFFIX STREQUAL "f")
      set(SCALAR float)
      set(SCALAR_NAME float)
    else()
      set(SCALAR double)
      set(SCALAR_NAME double)
    endif()
    set(keep "${CMAKE_CURRENT_BINARY_DIR}/keep/keep_${MODEL}_${SUFFIX}.c")
    configure_file(target/keep_table.c.in "${keep}" @ONLY)
    mechgen_embedded_add_kernels_only_image(kernels_only_${MODEL}_${SUFFIX}.elf
      SOURCES "${keep}" OBJECTS mechgen_model_${MODEL})
    list(APPEND images "\"${SUFFIX}\": \"$<TARGET_FILE:kernels_only_${MODEL}_${SUFFIX}.elf>\"")

    set(keep_fns "${CMAKE_CURRENT_BINARY_DIR}/keep/keep_functions_${MODEL}_${SUFFIX}.cpp")
    configure_file(target/keep_functions.cpp.in "${keep_fns}" @ONLY)
    add_library(mechgen_kernel_fns_${MODEL}_${SUFFIX} OBJECT "${keep_fns}")
    mechgen_embedded_flags(mechgen_kernel_fns_${MODEL}_${SUFFIX})
    target_compile_options(mechgen_kernel_fns_${MODEL}_${SUFFIX} PRIVATE -fstack-usage -fcallgraph-info=su)
    mechgen_embedded_add_kernels_only_image(kernel_fns_${MODEL}_${SUFFIX}.elf
      OBJECTS mechgen_kernel_fns_${MODEL}_${SUFFIX})
    list(APPEND fn_images "\"${SUFFIX}\": \"$<TARGET_FILE:kernel_fns_${MODEL}_${SUFFIX}.elf>\"")
    list(APPEND fn_objdirs
         "\"${SUFFIX}\": \"${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/mechgen_kernel_fns_${MODEL}_${SUFFIX}.dir\"")
  endforeach()
  list(JOIN images ", " images)
  list(JOIN fn_images ", " fn_images)
  list(JOIN fn_objdirs ", " fn_objdirs)
  list(APPEND manifest_models
    "    {\"name\": \"${MODEL}\", \"c_prefix\": \"${C_PREFIX}\", \"namespace\": \"${CXX_NAMESPACE}\", \"baked\": ${baked},\n     \"header\": \"${MECHGEN_REPO_ROOT}/generated/${MODEL}/${C_PREFIX}_${MODEL}.h\",\n     \"object_dir\": \"${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/mechgen_model_${MODEL}.dir\",\n     \"kernels_only\": {${images}},\n     \"kernel_functions\": {${fn_images}},\n     \"kernel_functions_object_dirs\": {${fn_objdirs}}}")
endforeach()

# ---- manifest for the scripts -------------------------------------------------------------------
list(JOIN MECHGEN_EMBEDDED_COMMON_FLAGS " " MECHGEN_EMBEDDED_COMMON_FLAGS_TEXT)
list(JOIN MECHGEN_EMBEDDED_CXX_FLAGS " " MECHGEN_EMBEDDED_CXX_FLAGS_TEXT)
list(JOIN manifest_models ",\n" manifest_models)
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/embedded_manifest.json" CONTENT
"{
  \"repo_root\": \"${MECHGEN_REPO_ROOT}\",
  \"cross_prefix\": \"${MECHGEN_ARM_TRIPLE}-\",
  \"compile_flags\": \"${CMAKE_CXX_FLAGS} ${MECHGEN_EMBEDDED_COMMON_FLAGS_TEXT} ${MECHGEN_EMBEDDED_CXX_FLAGS_TEXT} ${MECHGEN_EMBEDDED_EXTRA_FLAGS}\",
  \"extra_flags\": \"${MECHGEN_EMBEDDED_EXTRA_FLAGS}\",
  \"qemu_image\": \"$<TARGET_FILE:mechgen_qemu.elf>\",
  \"baseline_image\": \"$<TARGET_FILE:kernels_only_baseline.elf>\",
  \"include_dirs\": [\"${MECHGEN_REPO_ROOT}/runtime\", \"${MECHGEN_REPO_ROOT}/generated\"],
  \"models\": [
${manifest_models}
  ]
}
")

# ---- local test (the driver script is the real entry point) ------------------------------------
enable_testing()
find_program(MECHGEN_QEMU qemu-system-arm)
if(MECHGEN_QEMU)
  add_test(NAME embedded_qemu_image_runs
           COMMAND ${MECHGEN_QEMU} -M mps2-an386 -nographic -monitor none
                   -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:mechgen_qemu.elf>)
  set_tests_properties(embedded_qemu_image_runs PROPERTIES TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "MECHGEN_EMBEDDED END records=[0-9]+ errors=0")
endif()

# ---- (d) the prismatic delta's print-volume float sweep on the target ----------------------------
# delta_print_sweep.elf: host/delta_print_sweep.hpp run in QEMU (target/delta_print_sweep_main.cpp),
# so that docs/embedded.md can give the float error of the kernels as the cross compiler built them
# (fused multiply-adds included). Built when the model is there with the default C prefix and the
# hand-written Marlin-style kernels are found.
set(MECHGEN_HANDWRITTEN_DIR "${MECHGEN_REPO_ROOT}/bench/handwritten" CACHE PATH
    "folder of prismatic_delta_handwritten.hpp")
if("prismatic_delta" IN_LIST MECHGEN_MODELS AND MECHGEN_prismatic_delta_C_PREFIX STREQUAL "mechgen"
   AND EXISTS "${MECHGEN_HANDWRITTEN_DIR}/prismatic_delta_handwritten.hpp")
  add_executable(delta_print_sweep.elf target/delta_print_sweep_main.cpp
                 $<TARGET_OBJECTS:mechgen_board> $<TARGET_OBJECTS:mechgen_model_prismatic_delta>)
  mechgen_embedded_flags(delta_print_sweep.elf)
  target_include_directories(delta_print_sweep.elf PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/host"
                             "${MECHGEN_HANDWRITTEN_DIR}")
  mechgen_embedded_link(delta_print_sweep.elf)
endif()
