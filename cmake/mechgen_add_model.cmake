# mechgen_add_model(<target> MODEL file.yaml [OUTPUT_DIR dir] [BAKE] [NAMESPACE ns] [C_PREFIX p])
#
# Generates a model's kernels at build time (`mechgen generate`, rerun when the model file or
# the generator changes) and makes two targets of them:
#   <target>    INTERFACE library: the C++ kernels, #include <model/model.hpp>, links mechgen::runtime
#   <target>_c  static library: the C ABI (#include "<prefix>_<model>.h")
# The files land in OUTPUT_DIR/<model>/ (default: ${CMAKE_CURRENT_BINARY_DIR}/<target>_generated).
# Their names depend on the model's kernels, but the only ones a build rule needs are fixed by
# the model's name and the C prefix: <prefix>_<model>.cpp (compiled) and the headers, which the
# compiler's dependency scan follows. `generate` rewrites only the files whose content changed,
# so an edit of the model recompiles only what includes a changed file.
# Works with the installed package (find_package(mechgen)) and inside mechgen's own tree.
#
# Without the generator (a kernels-only build, MECHGEN_KERNELS_ONLY, e.g. cross-compiling for a
# microcontroller) the kernels come from the host: set MECHGEN_EXECUTABLE to a mechgen built for
# the host and the rule runs it; or leave it unset and the files must already be in
# OUTPUT_DIR/<model>/ (`mechgen generate file.yaml -o OUTPUT_DIR` on the host, or committed).
include_guard(GLOBAL)

function(mechgen_add_model target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "BAKE" "MODEL;OUTPUT_DIR;NAMESPACE;C_PREFIX" "")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mechgen_add_model: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_MODEL)
    message(FATAL_ERROR "mechgen_add_model(${target}): MODEL file.yaml is required")
  endif()
  get_filename_component(model_file "${ARG_MODEL}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT EXISTS "${model_file}")
    message(FATAL_ERROR "mechgen_add_model(${target}): no model file ${model_file}")
  endif()
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/${target}_generated")
  endif()
  get_filename_component(output_dir "${ARG_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  if(NOT ARG_C_PREFIX)
    set(ARG_C_PREFIX mechgen)
  endif()

  # The model's name (its folder and file names) from the top-level `name:` key; the model file
  # is a configure dependency, so a renamed model reconfigures.
  file(STRINGS "${model_file}" name_lines REGEX "^name:[ \t]*[A-Za-z_][A-Za-z0-9_]*")
  list(LENGTH name_lines name_count)
  if(NOT name_count EQUAL 1)
    message(FATAL_ERROR "mechgen_add_model(${target}): ${model_file} has no single top-level 'name:'")
  endif()
  string(REGEX REPLACE "^name:[ \t]*([A-Za-z_][A-Za-z0-9_]*).*" "\\1" model "${name_lines}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${model_file}")

  set(options -o "${output_dir}" --c-prefix ${ARG_C_PREFIX})
  if(ARG_BAKE)
    list(APPEND options --bake)
  endif()
  if(ARG_NAMESPACE)
    list(APPEND options --namespace ${ARG_NAMESPACE})
  endif()

  set(folder "${output_dir}/${model}")
  set(c_source "${folder}/${ARG_C_PREFIX}_${model}.cpp")
  # mechgen::mechgen is an ALIAS in mechgen's tree and an imported target when installed.
  if(TARGET mechgen::mechgen)
    get_target_property(generator mechgen::mechgen ALIASED_TARGET)
    if(NOT generator)
      set(generator mechgen::mechgen)
    endif()
    set(generator_command "$<TARGET_FILE:${generator}>")
  elseif(MECHGEN_EXECUTABLE)
    set(generator "${MECHGEN_EXECUTABLE}")
    set(generator_command "${MECHGEN_EXECUTABLE}")
  else()
    if(NOT EXISTS "${c_source}")
      message(FATAL_ERROR "mechgen_add_model(${target}): no generator in this build (kernels only) and no "
                          "${c_source}: generate on the host (mechgen generate ${model_file} -o ${output_dir}"
                          " --c-prefix ${ARG_C_PREFIX}) or set MECHGEN_EXECUTABLE to a host mechgen")
    endif()
    _mechgen_model_targets(${target} "${output_dir}" "${folder}" "${c_source}")
    return()
  endif()
  set(stamp "${CMAKE_CURRENT_BINARY_DIR}/${target}.mechgen_stamp")
  # The stamp is the rule's output; the generated files are byproducts, so that a file
  # `generate` left untouched (same content, old timestamp) neither reruns the rule nor
  # recompiles what includes it. Ninja must know every header the rule writes: one it knows
  # only from a compiler's dependency file is looked at before the rule runs, and an object
  # including it would rebuild one build late. Which headers there are depends on the model's
  # kernels, so they are those of the last generation (a changed set reconfigures, through
  # CONFIGURE_DEPENDS; an edited model reconfigures anyway) besides the three fixed names.
  file(GLOB generated_files CONFIGURE_DEPENDS "${folder}/*")
  set(byproducts "${c_source}" "${folder}/${ARG_C_PREFIX}_${model}.h" "${folder}/${model}.hpp" ${generated_files})
  list(REMOVE_DUPLICATES byproducts)
  add_custom_command(
    OUTPUT "${stamp}"
    BYPRODUCTS ${byproducts}
    COMMAND "${generator_command}" generate "${model_file}" ${options}
    COMMAND "${CMAKE_COMMAND}" -E touch "${stamp}"
    DEPENDS "${model_file}" ${generator}
    COMMENT "mechgen generate ${model} (${target})"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS "${stamp}")
  _mechgen_model_targets(${target} "${output_dir}" "${folder}" "${c_source}")
  add_dependencies(${target} ${target}_generate)
  add_dependencies(${target}_c ${target}_generate)
endfunction()

# <target> (the C++ kernels, header-only) and <target>_c (the C ABI, static) on a model's files.
function(_mechgen_model_targets target output_dir folder c_source)
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE "${output_dir}")
  target_link_libraries(${target} INTERFACE mechgen::runtime)
  # A large model's C ABI is split into <prefix>_<model>_part<N>.cpp (docs/architecture.md); which
  # parts there are is known from the last generation (the reconfigure above), so the very first
  # build of such a model lacks them and links only from the next build on.
  string(REGEX REPLACE "\\.cpp$" "_part*.cpp" parts_pattern "${c_source}")
  file(GLOB c_parts CONFIGURE_DEPENDS "${parts_pattern}")
  add_library(${target}_c STATIC "${c_source}" ${c_parts})
  target_include_directories(${target}_c PUBLIC "${folder}")
  target_link_libraries(${target}_c PUBLIC mechgen::runtime)
endfunction()
