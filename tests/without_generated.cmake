# The generator needs none of generated/: a scratch build of this source tree configures with
# MECHGEN_GENERATED_DIR pointing at an empty folder, and, configured with the real generated/,
# the plan of building the mechgen target (`make -n`, nothing compiled) compiles and includes
# nothing from generated/ or reproduce/generated/. Building mechgen for real in the empty
# configuration takes about 2 minutes on 2 cores, too long for every test run: do it by hand,
#   cmake -S . -B /tmp/nogen -DMECHGEN_TESTS=OFF -DMECHGEN_BENCHMARKS=OFF -DMECHGEN_GENERATED_DIR=/tmp/empty
#   cmake --build /tmp/nogen -j2 --target mechgen
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/no-generated)
foreach(configuration empty full)
  if(configuration STREQUAL empty)
    set(generated ${SCRATCH}/no-generated)
  else()
    set(generated ${SOURCE}/generated)
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${SCRATCH}/build-${configuration} -G "Unix Makefiles"
                          -DCMAKE_BUILD_TYPE=Release -DMECHGEN_TESTS=OFF -DMECHGEN_BENCHMARKS=OFF
                          -DMECHGEN_GENERATED_DIR=${generated}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "configuring with MECHGEN_GENERATED_DIR=${generated} failed:\n${out}\n${err}")
  endif()
  # -k: a dry run cannot link (no library is built), the rest of the plan is complete
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/build-${configuration} --target mechgen -- -n -k
                  OUTPUT_VARIABLE plan ERROR_VARIABLE err)
  # the plan is the real one: it compiles the generator and the command's own sources
  foreach(source generator/derive/derivation.cpp generator/cli/kernel_library.cpp)
    string(FIND "${plan}" "${SOURCE}/${source}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the plan of building mechgen (${configuration}) compiles no ${source}:\n${plan}\n${err}")
    endif()
  endforeach()
  foreach(folder ${SOURCE}/generated ${SOURCE}/reproduce/generated ${generated})
    string(FIND "${plan}" "${folder}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "building mechgen (${configuration}) reads ${folder}:\n${plan}")
    endif()
  endforeach()
endforeach()
# and the check can see generated code where it is used: the kernels' static library
execute_process(COMMAND ${CMAKE_COMMAND} --build ${SCRATCH}/build-full --target mechgen_kernels -- -n -k
                OUTPUT_VARIABLE plan ERROR_VARIABLE err)
string(FIND "${plan}" "${SOURCE}/generated" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the plan of mechgen_kernels does not mention ${SOURCE}/generated: the check sees nothing")
endif()
file(REMOVE_RECURSE ${SCRATCH})
message(STATUS "mechgen configures with an empty generated folder and builds from none of generated/")
