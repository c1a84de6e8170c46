# Tests in tiers (GiNaC's practice): exact results and papers' numbers, randomized
# consistency against independent references and GiNaC, and the files the generator writes.
find_package(GTest REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
include(GoogleTest)

set(MECHGEN_SOURCE_DIR ${PROJECT_SOURCE_DIR})

# mechgen_test(name sources... [COST c]): COST tells ctest -j to start the long tests first, so
# that one does not run alone at the end (a fresh build has no timings of its own to go by).
function(mechgen_test name)
  cmake_parse_arguments(ARG "" "COST" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main Eigen3::Eigen mechgen_runtime mechgen_references)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/reference
                             ${PROJECT_SOURCE_DIR}/bench/handwritten)
  target_compile_definitions(${name} PRIVATE MECHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_COST)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Independent references checked against the papers' identities (no generator involved).
mechgen_test(test_prismatic_delta_reference reference/test_prismatic_delta_reference.cpp)
mechgen_test(test_trajectory reference/test_trajectory.cpp)
mechgen_test(test_simulate reference/test_simulate.cpp)
mechgen_test(test_capaman_reference reference/test_capaman_reference.cpp)
mechgen_test(test_rotary_delta_reference reference/test_rotary_delta_reference.cpp)

# The generator's units.
mechgen_test(test_loader generator/test_loader.cpp)
target_link_libraries(test_loader PRIVATE mechgen_generator)
mechgen_test(test_optimiser generator/test_optimiser.cpp)
target_link_libraries(test_optimiser PRIVATE mechgen_generator)
mechgen_test(test_parameter_split generator/test_parameter_split.cpp)
target_link_libraries(test_parameter_split PRIVATE mechgen_generator)
mechgen_test(test_sparse_elimination generator/test_sparse_elimination.cpp)
target_link_libraries(test_sparse_elimination PRIVATE mechgen_generator)
mechgen_test(test_literals generator/test_literals.cpp)
target_link_libraries(test_literals PRIVATE mechgen_generator)
mechgen_test(test_printer generator/test_printer.cpp)
target_link_libraries(test_printer PRIVATE mechgen_generator)
mechgen_test(test_source_text generator/test_source_text.cpp)
target_link_libraries(test_source_text PRIVATE mechgen_generator)
mechgen_test(test_derivation generator/test_derivation.cpp)
target_link_libraries(test_derivation PRIVATE mechgen_generator)
# distance constraints whose length is a parameter, a definition, an actuated or a dependent coordinate.
mechgen_test(test_distance_lengths generator/test_distance_lengths.cpp)
target_link_libraries(test_distance_lengths PRIVATE mechgen_generator)
# the `sensitivities` key: kernel names, located errors, the slider's closed-form derivatives.
mechgen_test(test_sensitivity_derivation generator/test_sensitivity_derivation.cpp)
target_link_libraries(test_sensitivity_derivation PRIVATE mechgen_generator)
mechgen_test(test_trigonometric_inverse generator/test_trigonometric_inverse.cpp)
target_link_libraries(test_trigonometric_inverse PRIVATE mechgen_generator)
# `mechgen gcode`'s G-code reader and motion planner (hand-computed profiles).
mechgen_test(test_motion_planner generator/test_motion_planner.cpp)
target_link_libraries(test_motion_planner PRIVATE mechgen_gcode)

# `mechgen calibrate`'s units (calibration/): Levenberg–Marquardt with hand-written providers,
# the probe table's errors, the calibrated delta's firmware lines.
mechgen_test(test_calibration calibration/test_levenberg_marquardt.cpp calibration/test_probe_table.cpp
             calibration/test_delta_firmware.cpp calibration/test_rrf_method.cpp)
target_link_libraries(test_calibration PRIVATE mechgen_calibration)

# The independent side of the calibration as a program: synthetic probes, RepRapFirmware's method.
add_executable(delta_probe_tool calibration/delta_probe_tool.cpp)
target_link_libraries(delta_probe_tool PRIVATE Eigen3::Eigen)
target_include_directories(delta_probe_tool PRIVATE ${PROJECT_SOURCE_DIR}/tests/reference)

# The emitted kernels of the prismatic delta vs the reference and vs GiNaC.
mechgen_test(test_prismatic_delta_kinematics prismatic_delta/test_kinematics.cpp)
target_link_libraries(test_prismatic_delta_kinematics PRIVATE mechgen_generator mechgen_kernels)
mechgen_test(test_prismatic_delta_dynamics prismatic_delta/test_dynamics.cpp)
target_link_libraries(test_prismatic_delta_dynamics PRIVATE mechgen_generator mechgen_kernels)
mechgen_test(test_prismatic_delta_forward_dynamics prismatic_delta/test_forward_dynamics.cpp)
target_link_libraries(test_prismatic_delta_forward_dynamics PRIVATE mechgen_kernels)
# The delta's parameter-sensitivity kernels vs central differences and the reference (Richardson).
mechgen_test(test_prismatic_delta_sensitivity prismatic_delta/test_sensitivity.cpp)
target_link_libraries(test_prismatic_delta_sensitivity PRIVATE mechgen_kernels)
mechgen_test(test_generated_vs_symbolic generator/test_generated_vs_symbolic.cpp COST 100)
target_link_libraries(test_generated_vs_symbolic PRIVATE mechgen_generator mechgen_kernels)
if(MECHGEN_SANITIZE)
  # GiNaC's evaluation under ASan is the suite's longest item (88 s for CaPaMan at 250 states in
  # a clean run): 100 states there, for the memory checks along every kernel; the agreement itself
  # is measured on 1000 in Release
  target_compile_definitions(test_generated_vs_symbolic PRIVATE MECHGEN_SYMBOLIC_STATES=100)
endif()

# The C ABI from C: status names and version macros, two models linked into one program.
add_executable(test_c_abi_status_and_version c_abi/test_status_and_version.c)
target_link_libraries(test_c_abi_status_and_version PRIVATE mechgen_kernels)
set_target_properties(test_c_abi_status_and_version PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_definitions(test_c_abi_status_and_version PRIVATE MECHGEN_PROJECT_VERSION="${PROJECT_VERSION}"
                           MECHGEN_PROJECT_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
                           MECHGEN_PROJECT_VERSION_MINOR=${PROJECT_VERSION_MINOR}
                           MECHGEN_PROJECT_VERSION_PATCH=${PROJECT_VERSION_PATCH})
add_test(NAME c_abi_status_and_version COMMAND test_c_abi_status_and_version)
# The Python package (python/mechgen) against the C++ kernels, from the build tree; the installed
# package is checked by consumer_find_package. Debian's python3 with python3-numpy. In the
# sanitizer build the kernels' libraries need the sanitizers' runtimes loaded first (python3 is
# not built with them), and the interpreter's own allocations are not ours to check for leaks.
set(MECHGEN_PYTHON_ENV PYTHONDONTWRITEBYTECODE=1)
if(MECHGEN_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND MECHGEN_PYTHON_ENV "LD_PRELOAD=${asan_runtime}:${ubsan_runtime}" ASAN_OPTIONS=detect_leaks=0)
endif()
add_test(NAME python_package
         COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_SOURCE_DIR}/python MECHGEN_KERNEL_PATH=${MECHGEN_KERNEL_DIR}
                 MECHGEN_EXECUTABLE=$<TARGET_FILE:mechgen> ${MECHGEN_PYTHON_ENV}
                 /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/test_mechgen.py -v)
set_tests_properties(python_package PROPERTIES TIMEOUT 120)
# examples/python/workspace_map.py runs and writes its figure.
add_test(NAME python_workspace_example
         COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_SOURCE_DIR}/python MECHGEN_KERNEL_PATH=${MECHGEN_KERNEL_DIR}
                 ${MECHGEN_PYTHON_ENV} MPLBACKEND=Agg
                 /usr/bin/python3 ${PROJECT_SOURCE_DIR}/examples/python/workspace_map.py
                 -o ${CMAKE_CURRENT_BINARY_DIR}/workspace_map.png)
set_tests_properties(python_workspace_example PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "wrote .*workspace_map.png")

# The batch entry points against the scalar ones, every kernel of every model (from C).
add_executable(test_c_abi_batch c_abi/test_batch.c)
target_link_libraries(test_c_abi_batch PRIVATE mechgen_kernels)
set_target_properties(test_c_abi_batch PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_STANDARD_REQUIRED ON)
add_test(NAME c_abi_batch COMMAND test_c_abi_batch)
# The prepared form against the kernels with parameters, every kernel of every model (from C).
add_executable(test_c_abi_prepared c_abi/test_prepared.c)
target_link_libraries(test_c_abi_prepared PRIVATE mechgen_kernels)
set_target_properties(test_c_abi_prepared PROPERTIES LINKER_LANGUAGE CXX C_STANDARD 99 C_STANDARD_REQUIRED ON)
add_test(NAME c_abi_prepared COMMAND test_c_abi_prepared)

# The batch kernels on SIMD lanes (mechgen/simd.hpp) against the scalar kernel, bit for bit per
# lane, through the C++ template and the C ABI, on groups that mix ok and failing states.
if("prismatic_delta" IN_LIST MECHGEN_MODELS AND "rotary_delta" IN_LIST MECHGEN_MODELS AND
   "planar_five_bar" IN_LIST MECHGEN_MODELS)
  mechgen_test(test_batch_simd batch/test_batch_simd.cpp)
  target_link_libraries(test_batch_simd PRIVATE mechgen_kernels)
  # the same for AVX2 lanes (run_batch's AVX transposition; the C ABI part is the library's, built
  # with the default flags); -ffp-contract=off as bench/batch's (scalar and lanes round alike)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=x86-64-v3" MECHGEN_TEST_BATCH_NATIVE_ACCEPTED)
  if(MECHGEN_TEST_BATCH_NATIVE_ACCEPTED)
    mechgen_test(test_batch_simd_native batch/test_batch_simd.cpp)
    target_link_libraries(test_batch_simd_native PRIVATE mechgen_kernels)
    target_compile_options(test_batch_simd_native PRIVATE -march=x86-64-v3 -ffp-contract=off)
  endif()
  # and for AVX-512 lanes (8 double / 16 float: run_batch's AVX transposition by two halves)
  check_cxx_compiler_flag("-march=x86-64-v4" MECHGEN_TEST_BATCH_AVX512_ACCEPTED)
  if(MECHGEN_TEST_BATCH_AVX512_ACCEPTED)
    mechgen_test(test_batch_simd_avx512 batch/test_batch_simd.cpp)
    target_link_libraries(test_batch_simd_avx512 PRIVATE mechgen_kernels)
    target_compile_options(test_batch_simd_avx512 PRIVATE -march=x86-64-v4 -ffp-contract=off)
  endif()
endif()

# The command line, and regeneration of generated/ byte for byte.
mechgen_test(test_cli generator/test_cli.cpp)
target_link_libraries(test_cli PRIVATE mechgen_generator)
target_compile_definitions(test_cli PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>")
# mechgen gcode on the committed sliced job (examples/gcode/) against mechgen eval; eval --keep-inputs.
mechgen_test(test_gcode_cli generator/test_gcode_cli.cpp)
target_link_libraries(test_gcode_cli PRIVATE yaml-cpp)
target_compile_definitions(test_gcode_cli PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>")
add_dependencies(test_gcode_cli mechgen mechgen_shared_kernels)
# mechgen simulate through the compiled kernels: free motion, forces, hold, failures.
mechgen_test(test_simulate_cli generator/test_simulate_cli.cpp)
target_compile_definitions(test_simulate_cli PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>"
                           MECHGEN_KERNEL_DIR="${MECHGEN_KERNEL_DIR}")
add_dependencies(test_simulate_cli mechgen mechgen_shared_kernels)
# mechgen identify on synthetic motions from the independent references: masses, base parameters.
mechgen_test(test_identify_cli generator/test_identify_cli.cpp)
target_compile_definitions(test_identify_cli PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>"
                           MECHGEN_KERNEL_DIR="${MECHGEN_KERNEL_DIR}")
add_dependencies(test_identify_cli mechgen mechgen_shared_kernels)
# generate replaces a model's folder as a whole: kill -9 at any moment, I/O errors, timestamps.
mechgen_test(test_generate_atomic generator/test_generate_atomic.cpp COST 50)
target_compile_definitions(test_generate_atomic PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>")
add_dependencies(test_generate_atomic mechgen)
if(MECHGEN_SANITIZE)
  # each moment is two generations (killed, then recovering): ~16 s of CaPaMan under ASan. The
  # sanitizers look for memory errors along every path (the recovering run's removal of a killed
  # run's staging folder among them), which 6 moments cover (the write phase has its own pause
  # points), and those paths are the same for any model: here the prismatic delta, which
  # generates about six times faster. The Release build kills CaPaMan's at all 20.
  target_compile_definitions(test_generate_atomic PRIVATE MECHGEN_KILL_MOMENTS=6 MECHGEN_KILL_MODEL="prismatic_delta")
endif()
# mechgen runs the kernels through their shared libraries (build/kernels/libmechgen_<model>.so);
# test_cli also hands it impostors (tests/support/fake_kernels.c), one folder each.
add_dependencies(test_cli mechgen mechgen_shared_kernels)
foreach(kind MALFORMED STALE NO_TABLE)
  string(TOLOWER ${kind} folder)
  add_library(fake_kernels_${folder} SHARED support/fake_kernels.c)
  target_compile_definitions(fake_kernels_${folder} PRIVATE FAKE_${kind})
  target_link_libraries(fake_kernels_${folder} PRIVATE mechgen_runtime)
  set_target_properties(fake_kernels_${folder} PROPERTIES OUTPUT_NAME mechgen_prismatic_delta
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_kernels/${folder})
  add_dependencies(test_cli fake_kernels_${folder})
endforeach()
target_compile_definitions(test_cli PRIVATE MECHGEN_KERNEL_DIR="${MECHGEN_KERNEL_DIR}"
                           MECHGEN_FAKE_KERNELS="${CMAKE_CURRENT_BINARY_DIR}/fake_kernels")
add_test(NAME regeneration_is_byte_identical
         COMMAND ${CMAKE_COMMAND} -DMECHGEN=$<TARGET_FILE:mechgen> -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/regenerated -P ${CMAKE_CURRENT_SOURCE_DIR}/regeneration.cmake)
set_tests_properties(regeneration_is_byte_identical PROPERTIES COST 50)
# generator/ names no model (tests/generator_names_no_model.cmake).
add_test(NAME generator_names_no_model
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/generator_names_no_model.cmake)
# The generator builds whatever state generated/ is in (configure-only: tests/without_generated.cmake).
add_test(NAME generator_configures_without_generated
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/without_generated
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/without_generated.cmake)
set_tests_properties(generator_configures_without_generated PROPERTIES TIMEOUT 300)

# The installed package from outside the tree: cmake --install of this build, then
# examples/consumer/ with find_package(mechgen) + mechgen_add_model, rebuilt after a touch and
# an edit of its model (tests/consumer.cmake). Ninja when there is one (as users mostly build).
find_program(MECHGEN_NINJA ninja)
if(MECHGEN_NINJA)
  set(consumer_generator Ninja)
else()
  set(consumer_generator "Unix Makefiles")
endif()
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/consumer "-DGENERATOR=${consumer_generator}"
                 "-DPYTHON_ENV=${MECHGEN_PYTHON_ENV}" -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 240)

# mechgen_add_model inside this tree (the in-tree mechgen target): the consumer's program on its
# own model, generated at build time into the build folder.
mechgen_add_model(consumer_3rpr MODEL ${PROJECT_SOURCE_DIR}/examples/consumer/consumer_3rpr.yaml C_PREFIX acme)
add_executable(consumer_in_tree ${PROJECT_SOURCE_DIR}/examples/consumer/main.cpp
                                ${PROJECT_SOURCE_DIR}/examples/consumer/inverse.cpp ${PROJECT_SOURCE_DIR}/examples/consumer/check.cpp)
target_link_libraries(consumer_in_tree PRIVATE consumer_3rpr consumer_3rpr_c)
add_test(NAME consumer_in_tree COMMAND consumer_in_tree)
# ... and with every option: BAKE NAMESPACE acme::kin C_PREFIX fw.
mechgen_add_model(consumer_3rpr_options MODEL ${PROJECT_SOURCE_DIR}/examples/consumer/consumer_3rpr.yaml
                  BAKE NAMESPACE acme::kin C_PREFIX fw)
mechgen_test(test_add_model_options generator/test_add_model_options.cpp)
target_link_libraries(test_add_model_options PRIVATE consumer_3rpr_options consumer_3rpr_options_c consumer_3rpr_c)
set_tests_properties(consumer_in_tree PROPERTIES PASS_REGULAR_EXPRESSION "consumer: ok")

# The kernels cross-compiled for a Cortex-M4F and run in QEMU (mps2-an386), compared with
# the host; plus the symbol checks of kernels-only images (tests/embedded/README.md).
option(MECHGEN_EMBEDDED_TESTS "Cross-compile the kernels and run them in QEMU" ON)
if(MECHGEN_EMBEDDED_TESTS AND MECHGEN_MODELS)
  string(REPLACE ";" "," models "${MECHGEN_MODELS}")
  add_test(NAME embedded_qemu
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/embedded/ctest_entry.sh $<TARGET_FILE:mechgen>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/embedded ${models})
  set_tests_properties(embedded_qemu PROPERTIES TIMEOUT 900 LABELS embedded COST 1000)
endif()
# examples/firmware/ cross-built: mechgen kernels only (no GiNaC, no yaml-cpp on the configure
# path), with the committed kernels and with a model generated by this build's mechgen.
if(MECHGEN_EMBEDDED_TESTS)
  add_test(NAME firmware_example_cross_build
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/firmware
                   -DHOST_MECHGEN=$<TARGET_FILE:mechgen> "-DGENERATOR=${consumer_generator}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware_example.cmake)
  set_tests_properties(firmware_example_cross_build PROPERTIES TIMEOUT 300 LABELS embedded)
endif()

# The paper's results programs run through (their numbers are asserted in the dynamics tests), and
# what they write is checked (tests/reproduce/check_outputs.py: summary.txt, CSV headers with units,
# 17 significant digits, no empty cell, the decimated plot files).
set(MECHGEN_CHECK_REPRODUCE /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reproduce/check_outputs.py)
if(TARGET reproduce_prismatic_delta)
  add_test(NAME reproduce_prismatic_delta
           COMMAND ${MECHGEN_CHECK_REPRODUCE} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_prismatic_delta
                   $<TARGET_FILE:reproduce_prismatic_delta> ${PROJECT_SOURCE_DIR}/models/prismatic_delta.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/reproduce_prismatic_delta)
endif()
# The uniform-rod variant the paper's program runs (reproduce/prismatic_delta_uniform.yaml): its
# compiled kernels, loaded by mechgen from their shared library, against GiNaC.
if(TARGET mechgen_prismatic_delta_uniform_shared)
  add_test(NAME check_prismatic_delta_uniform
           COMMAND mechgen check reproduce/prismatic_delta_uniform.yaml --samples 100
                   --kernels ${MECHGEN_KERNEL_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(check_prismatic_delta_uniform PROPERTIES
                       FAIL_REGULAR_EXPRESSION "FAILED;not checked;compiled kernels: none")
endif()
if(TARGET reproduce_capaman)
  add_test(NAME reproduce_capaman
           COMMAND ${MECHGEN_CHECK_REPRODUCE} ${CMAKE_CURRENT_BINARY_DIR}/reproduce_capaman
                   $<TARGET_FILE:reproduce_capaman> ${CMAKE_CURRENT_BINARY_DIR}/reproduce_capaman)
endif()

# The committed G-code job is what its slicing script writes.
add_test(NAME gcode_test_job_is_current
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/gcode/slice_test_object.py --check
                 ${PROJECT_SOURCE_DIR}/examples/gcode/test_cylinder.gcode)

# The benchmark's SymPy peer is what its script writes with Debian's python3-sympy.
add_test(NAME sympy_peer_is_current
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/sympy/prismatic_delta_sympy.py --check
                 ${PROJECT_SOURCE_DIR}/bench/sympy/prismatic_delta_sympy.c)

# docs/kernels.md lists what generated/ holds.
add_test(NAME kernel_table_is_current COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/kernel_table.py --check)

# CaPaMan (paper 002): the emitted kernels at the paper's poses and along its example.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/capaman)
  mechgen_test(test_capaman capaman/test_kinematics_and_dynamics.cpp capaman/test_vs_reference.cpp)
  target_link_libraries(test_capaman PRIVATE mechgen_kernels)
  mechgen_test(test_capaman_sensitivity capaman/test_sensitivity.cpp)
  target_link_libraries(test_capaman_sensitivity PRIVATE mechgen_kernels)
  mechgen_test(test_capaman_forward_dynamics capaman/test_forward_dynamics.cpp)
  target_link_libraries(test_capaman_forward_dynamics PRIVATE mechgen_kernels)
  # The same comparison with every 9x9 system solved by the planned eliminations' fallback
  # (MECHGEN_GENERAL_SOLVE), which real states hardly ever reach. Its own executable, without
  # mechgen_kernels: the kernels are templates, and one binary must not mix the two builds.
  add_executable(test_capaman_general_solve capaman/test_vs_reference.cpp capaman/test_forward_dynamics.cpp)
  target_link_libraries(test_capaman_general_solve PRIVATE GTest::gtest_main Eigen3::Eigen mechgen_runtime mechgen_references)
  target_include_directories(test_capaman_general_solve PRIVATE ${PROJECT_SOURCE_DIR}/tests/reference
                             ${PROJECT_SOURCE_DIR}/generated)
  target_compile_definitions(test_capaman_general_solve PRIVATE MECHGEN_GENERAL_SOLVE=1
                             MECHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_capaman_general_solve TEST_PREFIX "general_solve." DISCOVERY_TIMEOUT 60)
endif()

# The planar 3-RPR (models/planar_3rpr.yaml): the emitted kernels against the hand-written
# reference (tests/reference/planar_3rpr_reference.hpp), the energy balance, statuses.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/planar_3rpr)
  mechgen_test(test_planar_3rpr planar_3rpr/test_vs_reference.cpp)
  target_link_libraries(test_planar_3rpr PRIVATE mechgen_kernels)
endif()

# The calibrated delta (models/prismatic_delta_calibrated.yaml, issue 16): every kernel equals the
# symmetric model's at zero trims; its kinematics against the independent reference
# (tests/reference/calibrated_delta_reference.hpp) at random trims.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/prismatic_delta_calibrated AND EXISTS ${PROJECT_SOURCE_DIR}/generated/prismatic_delta)
  mechgen_test(test_prismatic_delta_calibrated prismatic_delta_calibrated/test_zero_trims.cpp
               prismatic_delta_calibrated/test_vs_reference.cpp)
  target_link_libraries(test_prismatic_delta_calibrated PRIVATE mechgen_kernels)
  # `mechgen calibrate`: its refusals, and (once the model's library has the sensitivity kernel)
  # its fits against the reference's probes and RepRapFirmware's method.
  set(calibrate_tests prismatic_delta_calibrated/test_calibrate_errors.cpp)
  file(STRINGS ${PROJECT_SOURCE_DIR}/generated/prismatic_delta_calibrated/mechgen_prismatic_delta_calibrated.h
       sensitivity_kernel REGEX "forward_kinematics_sensitivity_d")
  if(sensitivity_kernel)
    list(APPEND calibrate_tests prismatic_delta_calibrated/test_calibrate_cli.cpp)
  endif()
  mechgen_test(test_calibrate_cli ${calibrate_tests})
  target_compile_definitions(test_calibrate_cli PRIVATE MECHGEN_EXECUTABLE="$<TARGET_FILE:mechgen>")
  add_dependencies(test_calibrate_cli mechgen mechgen_shared_kernels)
endif()

# The Gough–Stewart platform (models/gough_stewart.yaml): the emitted kernels against the
# hand-written reference (tests/reference/gough_stewart_reference.hpp), the singularity measures,
# the energy balance; the direct kinematics from the leg lengths alone over 1000 poses.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/gough_stewart)
  mechgen_test(test_gough_stewart gough_stewart/test_vs_reference.cpp gough_stewart/test_assembly_mode.cpp)
  target_link_libraries(test_gough_stewart PRIVATE mechgen_kernels)
  # the same kernels baked (--bake) at build time, in float against the double ones: a baked
  # constant that cancelled unseen became −inf in float (generator/compile/dag.cpp). Only the
  # headers are used: the baked C ABI is not built.
  mechgen_add_model(gough_stewart_baked MODEL ${PROJECT_SOURCE_DIR}/models/gough_stewart.yaml BAKE
                    NAMESPACE mechgen::gough_stewart_baked OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/baked_kernels/baked)
  set_target_properties(gough_stewart_baked_c PROPERTIES EXCLUDE_FROM_ALL TRUE)
  mechgen_test(test_gough_stewart_baked gough_stewart/test_baked_float.cpp)
  target_link_libraries(test_gough_stewart_baked PRIVATE mechgen_kernels)
  target_include_directories(test_gough_stewart_baked PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/baked_kernels)
  add_dependencies(test_gough_stewart_baked gough_stewart_baked_generate)
endif()

# The rotary (Clavel) delta: the emitted kernels against the independent long-double reference.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/rotary_delta)
  mechgen_test(test_rotary_delta rotary_delta/test_vs_reference.cpp rotary_delta/test_singular.cpp)
  target_link_libraries(test_rotary_delta PRIVATE mechgen_kernels)
endif()

# The planar five-bar (models/planar_five_bar.yaml): the emitted kernels against the independent
# long-double reference (tests/reference/planar_five_bar_reference.hpp), statuses at singularities.
if(EXISTS ${PROJECT_SOURCE_DIR}/generated/planar_five_bar)
  mechgen_test(test_planar_five_bar planar_five_bar/test_vs_reference.cpp planar_five_bar/test_singular.cpp)
  target_link_libraries(test_planar_five_bar PRIVATE mechgen_kernels)
endif()

# Issue 5: the delta's float IK over the Anycubic Kossel's print volume, emitted against the
# hand-written Marlin-style IK on the same points (tests/embedded/host/delta_print_sweep.hpp).
# Both the largest error and the RMS are compared; the emitted IK adds the parameter-only l² last,
# to dx² + dy², as Marlin does (generator/compile/dag.cpp, make_sum).
if("prismatic_delta" IN_LIST MECHGEN_MODELS)
  add_executable(test_delta_float_error embedded/host/test_delta_float_error.cpp)
  target_link_libraries(test_delta_float_error PRIVATE GTest::gtest_main mechgen_runtime mechgen_kernels)
  target_include_directories(test_delta_float_error PRIVATE ${PROJECT_SOURCE_DIR}/tests/reference
                             ${PROJECT_SOURCE_DIR}/bench/handwritten)
  target_compile_definitions(test_delta_float_error PRIVATE MECHGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_delta_float_error DISCOVERY_TIMEOUT 60)
endif()

# Hostile model files (tests/models/hostile/, written by scripts/fuzz/make_hostile.py): each
# fails with its located error or generates C++ that compiles; none crashes, hangs or leaves files.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME hostile_models
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/models/hostile/run.py $<TARGET_FILE:mechgen>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/hostile ${CMAKE_CXX_COMPILER})
  set_tests_properties(hostile_models PROPERTIES TIMEOUT 600 COST 50)
endif()

# The loader's libFuzzer target (scripts/fuzz/run.sh configures a clang build with
# -DMECHGEN_FUZZ=ON and -fsanitize=fuzzer-no-link,address,undefined for everything).
option(MECHGEN_FUZZ "Build the libFuzzer target fuzz_loader (needs clang)" OFF)
if(MECHGEN_FUZZ)
  add_executable(fuzz_loader fuzz/fuzz_loader.cpp)
  target_link_libraries(fuzz_loader PRIVATE mechgen_generator)
  target_compile_options(fuzz_loader PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_loader PRIVATE -fsanitize=fuzzer)
  # clang warns where g++ does not (an unused private field of the emitter)
  target_compile_options(mechgen_generator PRIVATE -Wno-unused-private-field)
endif()
