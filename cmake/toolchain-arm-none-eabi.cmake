# CMake toolchain file: bare-metal Cortex-M4F (ARMv7E-M, FPv4-SP-D16, hard-float ABI) with Debian's
# arm-none-eabi GCC + newlib (packages gcc-arm-none-eabi, libnewlib-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib). Only the target CPU and the way to link bare metal live here; the
# optimisation and warning flags belong to the project (tests/embedded/CMakeLists.txt,
# examples/firmware/CMakeLists.txt). The embedded test and the firmware example both use it:
#
#   cmake -S tests/embedded -B build/embedded/target -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake
#   cmake -S examples/firmware -B build/firmware -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(MECHGEN_ARM_TRIPLE "arm-none-eabi" CACHE STRING "prefix of the cross tools (arm-none-eabi-gcc, ...)")
set(CMAKE_C_COMPILER   ${MECHGEN_ARM_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${MECHGEN_ARM_TRIPLE}-g++)
set(CMAKE_ASM_COMPILER ${MECHGEN_ARM_TRIPLE}-gcc)
find_program(CMAKE_OBJCOPY ${MECHGEN_ARM_TRIPLE}-objcopy)
find_program(CMAKE_OBJDUMP ${MECHGEN_ARM_TRIPLE}-objdump)
find_program(CMAKE_NM      ${MECHGEN_ARM_TRIPLE}-nm)
find_program(CMAKE_SIZE    ${MECHGEN_ARM_TRIPLE}-size)

# The compiler checks must not try to link a hosted program (there is no crt0 we use).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-M4 with its single-precision FPU; selects newlib's thumb/v7e-m+fp/hard multilib.
set(MECHGEN_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT   "${MECHGEN_ARM_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${MECHGEN_ARM_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${MECHGEN_ARM_CPU_FLAGS}")
# The project's own startup (tests/embedded/board/, examples/firmware/startup.c) replaces crt0; newlib-nano + libnosys only back the
# few libc/libm functions a kernel may pull in (and let a forbidden malloc link, so that the symbol
# check can name it instead of the link failing obscurely).
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "${MECHGEN_ARM_CPU_FLAGS} -nostartfiles --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
