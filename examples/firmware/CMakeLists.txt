# A firmware image for a Cortex-M4F that uses mechgen's kernels: the prismatic delta's inverse
# kinematics through the C ABI (main.c) and its forward kinematics through the C++ templates
# (round_trip.cpp). Cross-compiled, mechgen configures itself kernels only: the runtime headers
# and the committed kernels of generated/, no generator, so neither GiNaC nor yaml-cpp is looked
# for. Build (from the repository):
#
#   cmake -S examples/firmware -B build/firmware -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake
#   cmake --build build/firmware          # -> build/firmware/delta_firmware.elf
cmake_minimum_required(VERSION 3.18)
project(delta_firmware C CXX)
set(CMAKE_C_STANDARD 99)
set(CMAKE_CXX_STANDARD 17)

# The firmware profile, for this project's files and mechgen's kernels alike.
set(CMAKE_C_FLAGS "${CMAKE_C_FLAGS} -Os -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} -Os -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti")

set(MECHGEN_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "the mechgen checkout")
add_subdirectory(${MECHGEN_SOURCE_DIR} mechgen EXCLUDE_FROM_ALL)  # cross-compiling: kernels only

add_executable(delta_firmware main.c round_trip.cpp startup.c)
set_target_properties(delta_firmware PROPERTIES SUFFIX .elf)
target_compile_options(delta_firmware PRIVATE -Wall -Wextra -Wconversion -Wdouble-promotion -Werror)
target_link_libraries(delta_firmware PRIVATE mechgen::prismatic_delta_c mechgen::prismatic_delta)
target_link_options(delta_firmware PRIVATE -T ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m4f.ld
                    -Wl,-Map=$<TARGET_FILE:delta_firmware>.map)
set_target_properties(delta_firmware PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m4f.ld)

# A model of your own, generated at build time by a mechgen built for the host (the cross
# toolchain cannot run the generator): -DMECHGEN_EXECUTABLE=<host build>/generator/mechgen. This
# builds its C ABI for the target too (workcell_c; the C++ kernels are target workcell). Without
# MECHGEN_EXECUTABLE, mechgen_add_model takes files generated beforehand in its OUTPUT_DIR.
if(MECHGEN_EXECUTABLE)
  mechgen_add_model(workcell MODEL ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/consumer_3rpr.yaml C_PREFIX acme)
endif()
