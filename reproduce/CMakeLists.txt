# The papers' results, reproduced with the emitted kernels and runtime/ alone (one program per
# model; no generator, no GiNaC).
# The variants a program needs beyond models/ (their model files here, their kernels emitted
# into reproduce/generated/ and compared on regeneration like generated/).
file(GLOB MECHGEN_REPRODUCE_VARIANTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generated/*/mechgen_*.h)
if(MECHGEN_REPRODUCE_VARIANTS)
  # compiled once, in generator/ (mechgen_<variant>_objects, shared with its .so)
  add_library(mechgen_reproduce_variants STATIC)
  foreach(header ${MECHGEN_REPRODUCE_VARIANTS})
    get_filename_component(folder ${header} DIRECTORY)
    get_filename_component(variant ${folder} NAME)
    target_sources(mechgen_reproduce_variants PRIVATE $<TARGET_OBJECTS:mechgen_${variant}_objects>)
  endforeach()
  target_include_directories(mechgen_reproduce_variants PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/generated)
  target_link_libraries(mechgen_reproduce_variants PUBLIC mechgen_runtime)
endif()
if(EXISTS ${MECHGEN_GENERATED_DIR}/prismatic_delta AND
   EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/generated/prismatic_delta_uniform)
  add_executable(reproduce_prismatic_delta prismatic_delta.cpp)
  target_link_libraries(reproduce_prismatic_delta PRIVATE mechgen_kernels mechgen_reproduce_variants)
endif()
if(EXISTS ${MECHGEN_GENERATED_DIR}/capaman)
  add_executable(reproduce_capaman capaman.cpp)
  target_link_libraries(reproduce_capaman PRIVATE mechgen_kernels)
endif()
