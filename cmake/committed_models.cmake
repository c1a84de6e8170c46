# Where a folder of generated kernels keeps its models, for the full build (generator/) and the
# kernels-only build (committed_kernels.cmake) alike: one subfolder per model, named after it,
# with its C ABI header mechgen_<model>.h and its sources mechgen_<model>.cpp and, for a large
# model, mechgen_<model>_part<N>.cpp (docs/architecture.md).

# mechgen_committed_models(<dir> <out_var>): the names of the models in <dir>.
function(mechgen_committed_models dir out_var)
  file(GLOB headers CONFIGURE_DEPENDS ${dir}/*/mechgen_*.h)
  set(models "")
  foreach(header ${headers})
    get_filename_component(folder ${header} DIRECTORY)
    get_filename_component(model ${folder} NAME)
    list(APPEND models ${model})
  endforeach()
  set(${out_var} ${models} PARENT_SCOPE)
endfunction()

# mechgen_model_sources(<dir> <model> <out_var>): the C ABI sources of <dir>/<model>.
function(mechgen_model_sources dir model out_var)
  file(GLOB parts CONFIGURE_DEPENDS ${dir}/${model}/mechgen_${model}_part*.cpp)
  set(${out_var} ${dir}/${model}/mechgen_${model}.cpp ${parts} PARENT_SCOPE)
endfunction()
