# examples/consumer/ built against the installed package, as a user outside the tree would:
#   cmake -DBUILD=<mechgen build> -DSOURCE=<checkout> -DSCRATCH=<folder> [-DGENERATOR=Ninja] [-DPYTHON_ENV=VAR=value;...] -P consumer.cmake
# 1. cmake --install BUILD to SCRATCH/prefix (and pkg-config on its .pc file); 2. configure the consumer (a scratch copy) with
# find_package(mechgen), build and run it; 3. a build with nothing changed compiles nothing;
# 4. the model file touched (same content): generation runs, finds the files up to date, and
# nothing recompiles; 5. the model edited: generation runs, the objects that include generated
# files recompile, check.cpp (which includes none) does not, and the program still passes.
foreach(var BUILD SOURCE SCRATCH)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "consumer.cmake needs -D${var}=...")
  endif()
endforeach()
if(NOT GENERATOR)
  set(GENERATOR "Unix Makefiles")
endif()
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

function(expect_match output regex what)
  if(NOT output MATCHES "${regex}")
    message(FATAL_ERROR "${what}: no '${regex}' in:\n${output}")
  endif()
endfunction()

function(expect_no_match output regex what)
  if(output MATCHES "${regex}")
    message(FATAL_ERROR "${what}: unexpected '${regex}' in:\n${output}")
  endif()
endfunction()

set(prefix ${SCRATCH}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(file bin/mechgen include/mechgen/status.hpp lib/cmake/mechgen/mechgenConfig.cmake
             lib/cmake/mechgen/mechgenConfigVersion.cmake lib/cmake/mechgen/mechgen_add_model.cmake
             share/pkgconfig/mechgen-runtime.pc lib/mechgen/kernels/libmechgen_prismatic_delta.so
             lib/python3/dist-packages/mechgen/__init__.py)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "cmake --install did not install ${file}")
  endif()
endforeach()

# pkg-config finds the runtime headers through the installed mechgen-runtime.pc.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  run("pkg-config" ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/share/pkgconfig
      ${PKG_CONFIG} --cflags mechgen-runtime)
  string(REGEX REPLACE "^-I([^ \n]*).*" "\\1" include_dir "${output}")
  if(NOT EXISTS "${include_dir}/mechgen/status.hpp")
    message(FATAL_ERROR "pkg-config --cflags mechgen-runtime gave '${output}': no mechgen/status.hpp there")
  endif()
endif()

# The Python package against the installed libraries alone (no MECHGEN_KERNEL_PATH, no checkout):
# the delta's inverse kinematics on 1000 poses, the library found under the prefix.
set(python_check "import mechgen, numpy as np
m = mechgen.load('prismatic_delta')
assert m.library.startswith('${prefix}/'), m.library
q, status = m.inverse_kinematics(np.tile([0.0, 0.0, 0.03], (1000, 1)))
p = m.parameters  # carts at z + sqrt(l^2 - r^2), r = (s_B - s_P)/sqrt(3) from the centre (paper 001, eq. 6)
want = 0.03 + (p['l']**2 - ((p['s_B'] - p['s_P']) / 3**0.5)**2)**0.5
assert q.shape == (1000, 3) and (status == 0).all() and abs(q - want).max() < 1e-15, (q[0], want, status[0])
print('python: ok', m.library)")
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=MECHGEN_KERNEL_PATH ${PYTHON_ENV}
                        PYTHONPATH=${prefix}/lib/python3/dist-packages /usr/bin/python3 -c "${python_check}"
                WORKING_DIRECTORY ${SCRATCH} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "python: ok")
  message(FATAL_ERROR "the installed Python package failed (${rc}):\n${out}")
endif()

file(COPY ${SOURCE}/examples/consumer/ DESTINATION ${SCRATCH}/source)
set(build ${SCRATCH}/build)
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SCRATCH}/source -B ${build} -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
set(build_command ${CMAKE_COMMAND} --build ${build} -j2)
run("building the consumer" ${build_command})
expect_match("${output}" "mechgen generate consumer_3rpr" "first build")
run("running the consumer" ${build}/consumer)
expect_match("${output}" "consumer: ok" "the consumer")

# The first build after the first generation learns the model's file list (a glob in
# mechgen_add_model: reconfigure, generate again, all up to date) and compiles nothing; the
# next does nothing at all.
run("rebuilding after the first generation" ${build_command})
expect_no_match("${output}" "Building CXX|Linking" "the build after the first generation")
run("rebuilding with nothing changed" ${build_command})
expect_no_match("${output}" "mechgen generate|Building CXX|Linking" "a build with nothing changed")

# Timestamps have one-second resolution on some file systems: wait before each change.
set(model ${SCRATCH}/source/consumer_3rpr.yaml)
execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
file(TOUCH ${model})
run("rebuilding after touching the model" ${build_command})
expect_match("${output}" "mechgen generate consumer_3rpr" "touched model")
expect_match("${output}" "is up to date" "touched model")
expect_no_match("${output}" "Building CXX|Linking" "touched model (same content)")

execute_process(COMMAND ${CMAKE_COMMAND} -E sleep 1.1)
file(READ ${model} text)
string(REPLACE "max_iterations: 30" "max_iterations: 40" edited "${text}")
if(edited STREQUAL text)
  message(FATAL_ERROR "the consumer's model has no 'max_iterations: 30' to edit")
endif()
file(WRITE ${model} "${edited}")
run("rebuilding after editing the model" ${build_command})
expect_match("${output}" "mechgen generate consumer_3rpr" "edited model")
expect_match("${output}" "Building CXX[^\n]*main\\.cpp" "edited model")
expect_match("${output}" "Building CXX[^\n]*inverse\\.cpp" "edited model (a kernel header only)")
expect_match("${output}" "Building CXX[^\n]*acme_consumer_3rpr\\.cpp" "edited model")
expect_no_match("${output}" "Building CXX[^\n]*check\\.cpp" "edited model")
run("running the rebuilt consumer" ${build}/consumer)
expect_match("${output}" "consumer: ok" "the rebuilt consumer")
message(STATUS "consumer: installed, built, run, regenerated and rebuilt as expected")
