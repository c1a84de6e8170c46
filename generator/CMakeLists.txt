# The generator library and the mechgen command.
# The generator library, one folder per stage (docs/architecture.md):
# model/ (the shared vocabulary) → load/ → derive/ → plan/ → compile/ → emit/, and evaluate/
# (the checking evaluator that plan and `mechgen check` use).
add_library(mechgen_generator STATIC
  model/functions.cpp
  model/hash.cpp
  model/kernel_id.cpp
  load/loader.cpp
  load/numbers.cpp
  load/expression_text.cpp
  load/names.cpp
  load/reader.cpp
  load/reader_sections.cpp
  load/reader_expressions.cpp
  derive/derivation.cpp
  derive/kernels.cpp
  derive/dynamics_kernels.cpp
  derive/sensitivity.cpp
  derive/linear_algebra.cpp
  derive/strategies/strategies.cpp
  derive/strategies/quadratic_inverse.cpp
  derive/strategies/trigonometric_inverse.cpp
  derive/strategies/affine_difference_direct.cpp
  plan/plan.cpp
  plan/sparse_elimination.cpp
  compile/compile.cpp
  compile/program.cpp
  compile/parameter_split.cpp
  compile/dag.cpp
  compile/lowering.cpp
  compile/sharing.cpp
  compile/optimiser.cpp
  emit/emit_common.cpp
  emit/emit_cpp.cpp
  emit/emit_c_abi.cpp
  emit/prepared_form.cpp
  emit/program_printer.cpp
  emit/printer.cpp
  emit/literals.cpp
  emit/source_text.cpp
  evaluate/evaluate.cpp
  evaluate/sampling.cpp
  evaluate/identification.cpp)
target_include_directories(mechgen_generator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mechgen_generator PRIVATE MECHGEN_VERSION="${PROJECT_VERSION}")
target_link_libraries(mechgen_generator PUBLIC PkgConfig::GINAC yaml-cpp mechgen_runtime)
# Eigen (header-only, Debian's libeigen3-dev): the least squares of `mechgen identify`.
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(mechgen_generator PRIVATE Eigen3::Eigen)

# The committed kernels: one folder per model in MECHGEN_GENERATED_DIR (generated/ unless
# told otherwise; a build with an empty folder proves the generator needs none of it).
set(MECHGEN_GENERATED_DIR ${PROJECT_SOURCE_DIR}/generated CACHE PATH
    "The folder of committed generated kernels (one subfolder per model)")
# A model is a folder with its C ABI header (cmake/committed_models.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/committed_models.cmake)
mechgen_committed_models(${MECHGEN_GENERATED_DIR} MECHGEN_MODELS)
set(MECHGEN_BUILTIN_LIST "#define MECHGEN_BUILTIN_MODELS(X)")
foreach(model ${MECHGEN_MODELS})
  string(APPEND MECHGEN_BUILTIN_LIST " X(${model})")
endforeach()
set(MECHGEN_MODELS ${MECHGEN_MODELS} PARENT_SCOPE)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/linked_models.inc
     CONTENT "${MECHGEN_BUILTIN_LIST}\n")

# Each model's C ABI file is compiled once (position-independent), into an object library
# mechgen_<model>_objects that both the static and the shared library below take.
set(MECHGEN_KERNEL_DIR ${CMAKE_BINARY_DIR}/kernels)
set(MECHGEN_KERNEL_DIR ${MECHGEN_KERNEL_DIR} PARENT_SCOPE)
set(MECHGEN_VARIANT_DIR ${PROJECT_SOURCE_DIR}/reproduce/generated)
mechgen_committed_models(${MECHGEN_VARIANT_DIR} MECHGEN_VARIANTS)
set(kernel_folders "")
foreach(model ${MECHGEN_MODELS})
  list(APPEND kernel_folders ${MECHGEN_GENERATED_DIR}/${model})
endforeach()
foreach(model ${MECHGEN_VARIANTS})
  list(APPEND kernel_folders ${MECHGEN_VARIANT_DIR}/${model})
endforeach()
foreach(folder ${kernel_folders})
  get_filename_component(dir ${folder} DIRECTORY)
  get_filename_component(model ${folder} NAME)
  mechgen_model_sources(${dir} ${model} sources)
  add_library(mechgen_${model}_objects OBJECT ${sources})
  set_target_properties(mechgen_${model}_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(mechgen_${model}_objects PRIVATE mechgen_runtime)
endforeach()

# Every model's kernels as one static library, for the tests and benchmarks that call them
# directly (mechgen_kernels; cli::builtin_models() lists them). mechgen does not link it.
add_library(mechgen_kernels STATIC cli/linked_models.cpp)
foreach(model ${MECHGEN_MODELS})
  target_sources(mechgen_kernels PRIVATE $<TARGET_OBJECTS:mechgen_${model}_objects>)
endforeach()
target_include_directories(mechgen_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # cli/cli.hpp
target_include_directories(mechgen_kernels PUBLIC ${MECHGEN_GENERATED_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mechgen_kernels PUBLIC mechgen_runtime)

# ... and each model's kernels as a shared library, lib<prefix>_<model>.so, in one folder,
# which `mechgen eval` and `mechgen check` load at run time (generator/cli/kernel_library.cpp).
# Besides generated/, the variants the reproduce programs generate for themselves
# (reproduce/generated/). Target mechgen_shared_kernels builds them all.
add_custom_target(mechgen_shared_kernels)
foreach(model ${MECHGEN_MODELS} ${MECHGEN_VARIANTS})
  add_library(mechgen_${model}_shared SHARED $<TARGET_OBJECTS:mechgen_${model}_objects>)
  set_target_properties(mechgen_${model}_shared PROPERTIES OUTPUT_NAME mechgen_${model}
                        LIBRARY_OUTPUT_DIRECTORY ${MECHGEN_KERNEL_DIR})
  target_link_libraries(mechgen_${model}_shared PRIVATE mechgen_runtime)
  add_dependencies(mechgen_shared_kernels mechgen_${model}_shared)
endforeach()

# `mechgen gcode`'s G-code reader, motion planner and report (no GiNaC: unit-tested alone).
add_library(mechgen_gcode STATIC cli/gcode/gcode_parser.cpp cli/gcode/motion_planner.cpp cli/gcode/job_report.cpp)
target_include_directories(mechgen_gcode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(mechgen_gcode PUBLIC mechgen_runtime)

# The command: the generator and a loader of those libraries, no generated code.
add_executable(mechgen cli/main.cpp cli/help.cpp cli/arguments.cpp cli/output_file.cpp cli/progress.cpp cli/generate.cpp cli/output_directory.cpp cli/check.cpp cli/eval.cpp cli/sample.cpp
                       cli/gcode.cpp cli/kernel_library.cpp cli/simulate.cpp cli/simulate_setup.cpp cli/identify.cpp
                       cli/calibrate.cpp)
target_link_libraries(mechgen PRIVATE mechgen_generator mechgen_gcode mechgen_calibration ${CMAKE_DL_LIBS})
target_compile_definitions(mechgen PRIVATE MECHGEN_DEFAULT_KERNEL_DIR="${MECHGEN_KERNEL_DIR}")
add_executable(mechgen::mechgen ALIAS mechgen)
