# The papers' results, reproduced with the emitted kernels (one program per model).
if(TARGET mechgen_kernels AND EXISTS ${PROJECT_SOURCE_DIR}/generated/prismatic_delta)
  add_executable(reproduce_prismatic_delta prismatic_delta.cpp)
  target_link_libraries(reproduce_prismatic_delta PRIVATE mechgen_generator mechgen_kernels)
endif()
if(TARGET mechgen_kernels AND EXISTS ${PROJECT_SOURCE_DIR}/generated/capaman)
  add_executable(reproduce_capaman capaman.cpp)
  target_link_libraries(reproduce_capaman PRIVATE mechgen_kernels)
endif()
