# Compiler family layer for bare-metal Arm (GNU Arm Embedded, Debian gcc-arm-none-eabi + newlib).
# Do not use this file directly: a per-core file (cortex-m7.cmake, cortex-m4f.cmake, cortex-r5f.cmake)
# sets MINORCTL_TARGET_CPU_FLAGS, the board and friends, then includes this one.
# Decisions: docs/decisions/0001-bare-metal-build.md.
set(CMAKE_SYSTEM_NAME Generic)   # the top-level CMake leaves tests, tools and bench out for Generic
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
find_program(CMAKE_OBJCOPY arm-none-eabi-objcopy)
find_program(CMAKE_SIZE arm-none-eabi-size)
find_program(CMAKE_NM arm-none-eabi-nm)

# No OS to link a test program against: CMake's compiler checks build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

if(NOT DEFINED MINORCTL_TARGET_CPU_FLAGS)
  message(FATAL_ERROR "arm-none-eabi.cmake is the family layer: use toolchains/cortex-m7.cmake, cortex-m4f.cmake or cortex-r5f.cmake")
endif()

# Code generation that must be the same for every object in the image (so it is global, not on an
# INTERFACE target like the warning policy):
#  -ffunction-sections/-fdata-sections  with --gc-sections, dead code stays out of flash
#  -fno-exceptions -fno-rtti            the library's contract; keeps the unwinder out
#  -fno-threadsafe-statics              single-threaded start-up; avoids __cxa_guard_* (and their aborts)
#  -ffp-contract=off                    no fused multiply-add, so results match the host bit for bit
#  -fno-math-errno                      nobody reads errno; sqrt becomes one VSQRT, libm wrappers stay out
set(_minorctl_common "${MINORCTL_TARGET_CPU_FLAGS} -ffunction-sections -fdata-sections -ffp-contract=off -fno-math-errno")
set(CMAKE_C_FLAGS_INIT "${_minorctl_common}")
set(CMAKE_CXX_FLAGS_INIT "${_minorctl_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics ${MINORCTL_TARGET_CXX_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${MINORCTL_TARGET_CPU_FLAGS}")
# No crt0 (the board support, platform/cortex_m or platform/zynqmp, has its own reset handler) and no
# nosys.specs: nosys supplies _sbrk, which would make malloc silently work. nano.specs selects the small newlib and libstdc++.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${MINORCTL_TARGET_CPU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# NDEBUG: CMake's build types add -DNDEBUG; the board directory strips it again for the images, because
# there asserts are part of the safety design (they trap to the zero-torque handler). See decision 0001.

# Find nothing of the build host's libraries; Eigen is header-only and architecture independent, so its
# package config is taken from the host (the rest of find_package stays inside the toolchain).
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
