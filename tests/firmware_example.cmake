# examples/firmware/ cross-built for the Cortex-M4F as a firmware project would build it:
#   cmake -DSOURCE=<checkout> -DSCRATCH=<folder> -DHOST_MECHGEN=<host mechgen> [-DGENERATOR=Ninja] -P firmware_example.cmake
# 1. configured with find_package of PkgConfig and yaml-cpp disabled, so a configure path that
#    looked for GiNaC or yaml-cpp fails; built; the image has the C ABI's float inverse kinematics
#    and no heap, no double-precision helpers; 2. again with a host mechgen generating a model of
#    the project's own (mechgen_add_model in a kernels-only build): its C ABI builds for the target.
foreach(var SOURCE SCRATCH HOST_MECHGEN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "firmware_example.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT GENERATOR)
  set(GENERATOR "Unix Makefiles")
endif()
file(REMOVE_RECURSE ${SCRATCH})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

set(configure ${CMAKE_COMMAND} -S ${SOURCE}/examples/firmware -G ${GENERATOR}
    -DCMAKE_TOOLCHAIN_FILE=${SOURCE}/cmake/toolchain-arm-none-eabi.cmake
    -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON)

run("configure (committed kernels)" ${configure} -B ${SCRATCH}/committed)
file(STRINGS ${SCRATCH}/committed/CMakeCache.txt looked_for REGEX "^(GINAC|yaml-cpp|PKG_CONFIG)")
if(looked_for)
  message(FATAL_ERROR "the kernels-only configure looked for the generator's dependencies: ${looked_for}")
endif()
run("build (committed kernels)" ${CMAKE_COMMAND} --build ${SCRATCH}/committed)
set(image ${SCRATCH}/committed/delta_firmware.elf)
if(NOT EXISTS ${image})
  message(FATAL_ERROR "no ${image}")
endif()
run("arm-none-eabi-nm" arm-none-eabi-nm ${image})
if(NOT output MATCHES "T mechgen_prismatic_delta_inverse_kinematics_f\n")
  message(FATAL_ERROR "the image has no mechgen_prismatic_delta_inverse_kinematics_f:\n${output}")
endif()
foreach(forbidden malloc free _Znwj __aeabi_dadd __aeabi_dmul __aeabi_f2d printf)
  if(output MATCHES " ${forbidden}\n")
    message(FATAL_ERROR "the float firmware image links ${forbidden}:\n${output}")
  endif()
endforeach()

run("configure (host-generated model)" ${configure} -B ${SCRATCH}/host_generated -DMECHGEN_EXECUTABLE=${HOST_MECHGEN})
run("build (host-generated model)" ${CMAKE_COMMAND} --build ${SCRATCH}/host_generated)
file(GLOB_RECURSE archive ${SCRATCH}/host_generated/libworkcell_c.a)
if(NOT archive)
  message(FATAL_ERROR "the host-generated model's C ABI (libworkcell_c.a) was not built:\n${output}")
endif()
run("arm-none-eabi-nm" arm-none-eabi-nm ${archive})
if(NOT output MATCHES "T acme_consumer_3rpr_inverse_kinematics_f")
  message(FATAL_ERROR "libworkcell_c.a has no acme_consumer_3rpr_inverse_kinematics_f:\n${output}")
endif()
message(STATUS "firmware example: ok")
