# The generator library (load → derive → optimise → emit) and the mechgen command.
add_library(mechgen_generator STATIC
  loader.cpp
  derivation.cpp
  kernels.cpp
  linear_algebra.cpp
  plan.cpp
  sparse_elimination.cpp
  optimiser.cpp
  functions.cpp
  hash.cpp
  compile.cpp
  program_printer.cpp
  emit_common.cpp
  emit_cpp.cpp
  emit_c_abi.cpp
  kernel_id.cpp
  literals.cpp
  source_text.cpp
  printer.cpp
  evaluate.cpp
  sampling.cpp)
target_include_directories(mechgen_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mechgen_generator PRIVATE MECHGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(mechgen_generator PUBLIC PkgConfig::GINAC yaml-cpp mechgen_runtime)

# The committed kernels of every model in generated/ (their flat C ABI), compiled into
# mechgen so that `mechgen eval` runs them. The list is whatever folders generated/ holds.
file(GLOB MECHGEN_GENERATED_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/generated/*/mechgen_*.cpp)
set(MECHGEN_BUILTIN_LIST "#define MECHGEN_BUILTIN_MODELS(X)")
set(MECHGEN_MODELS "")
foreach(source ${MECHGEN_GENERATED_SOURCES})
  get_filename_component(folder ${source} DIRECTORY)
  get_filename_component(model ${folder} NAME)
  string(APPEND MECHGEN_BUILTIN_LIST " X(${model})")
  list(APPEND MECHGEN_MODELS ${model})
endforeach()
set(MECHGEN_MODELS ${MECHGEN_MODELS} PARENT_SCOPE)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_list.inc
     CONTENT "${MECHGEN_BUILTIN_LIST}\n")

add_library(mechgen_kernels STATIC ${MECHGEN_GENERATED_SOURCES} ${PROJECT_SOURCE_DIR}/generator/cli/builtin.cpp)
target_include_directories(mechgen_kernels PUBLIC ${PROJECT_SOURCE_DIR}/generated ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mechgen_kernels PUBLIC mechgen_runtime)

add_executable(mechgen cli/main.cpp cli/generate.cpp cli/output_directory.cpp cli/check.cpp cli/eval.cpp cli/sample.cpp)
target_link_libraries(mechgen PRIVATE mechgen_generator mechgen_kernels)
