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

  # mechgen::mechgen is an ALIAS in mechgen's tree and an imported target when installed.
  get_target_property(generator mechgen::mechgen ALIASED_TARGET)
  if(NOT generator)
    set(generator mechgen::mechgen)
  endif()
  set(folder "${output_dir}/${model}")
  set(c_source "${folder}/${ARG_C_PREFIX}_${model}.cpp")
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
    COMMAND "$<TARGET_FILE:${generator}>" generate "${model_file}" ${options}
    COMMAND "${CMAKE_COMMAND}" -E touch "${stamp}"
    DEPENDS "${model_file}" ${generator}
    COMMENT "mechgen generate ${model} (${target})"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS "${stamp}")

  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE "${output_dir}")
  target_link_libraries(${target} INTERFACE mechgen::runtime)
  add_dependencies(${target} ${target}_generate)

  # A large model's C ABI is split into <prefix>_<model>_part<N>.cpp (docs/architecture.md); which
  # parts there are is known from the last generation (the reconfigure above), so the very first
  # build of such a model lacks them and links only from the next build on.
  file(GLOB c_parts CONFIGURE_DEPENDS "${folder}/${ARG_C_PREFIX}_${model}_part*.cpp")
  add_library(${target}_c STATIC "${c_source}" ${c_parts})
  target_include_directories(${target}_c PUBLIC "${folder}")
  target_link_libraries(${target}_c PUBLIC mechgen::runtime)
  add_dependencies(${target}_c ${target}_generate)
endfunction()
