# The committed kernels of generated/ as targets a project links, one pair per model:
#   mechgen::<model>     INTERFACE: the C++ kernels (#include <<model>/<model>.hpp>), header-only
#   mechgen::<model>_c   static library: the C ABI (#include "mechgen_<model>.h")
# In the full build the C ABI library takes the object library generator/ compiles once
# (mechgen_<model>_objects); in a kernels-only build (MECHGEN_KERNELS_ONLY, e.g. a firmware
# cross build) it compiles the committed source itself, with the project's own flags.
set(MECHGEN_GENERATED_DIR ${PROJECT_SOURCE_DIR}/generated CACHE PATH
    "The folder of committed generated kernels (one subfolder per model)")
include(${CMAKE_CURRENT_LIST_DIR}/committed_models.cmake)
mechgen_committed_models(${MECHGEN_GENERATED_DIR} mechgen_committed)
foreach(model ${mechgen_committed})
  if(TARGET mechgen::${model})
    message(WARNING "mechgen: generated/${model} would shadow the target mechgen::${model}; not made")
    continue()
  endif()
  add_library(mechgen_model_${model} INTERFACE)
  target_include_directories(mechgen_model_${model} INTERFACE ${MECHGEN_GENERATED_DIR})
  target_link_libraries(mechgen_model_${model} INTERFACE mechgen_runtime)
  add_library(mechgen::${model} ALIAS mechgen_model_${model})

  if(TARGET mechgen_${model}_objects)
    add_library(mechgen_model_${model}_c STATIC $<TARGET_OBJECTS:mechgen_${model}_objects>)
  else()
    mechgen_model_sources(${MECHGEN_GENERATED_DIR} ${model} sources)
    add_library(mechgen_model_${model}_c STATIC ${sources})
  endif()
  target_include_directories(mechgen_model_${model}_c PUBLIC ${MECHGEN_GENERATED_DIR}/${model})
  target_link_libraries(mechgen_model_${model}_c PUBLIC mechgen_runtime)
  add_library(mechgen::${model}_c ALIAS mechgen_model_${model}_c)
endforeach()
