# Embedded Linux on a 64-bit Arm board (SocketCAN), Debian's g++-aarch64-linux-gnu.
# CTest runs the unit tests through qemu-aarch64-static, with the cross libc as its root.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/usr/aarch64-linux-gnu)

# Same numbers as the host and the Cortex-M builds: no fused multiply-add (GCC fuses by default in C++).
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")

# Libraries and headers come from the cross root only. Packages: BOTH, because on Debian the
# architecture-specific package configs live under lib/<multiarch>/cmake (and CMake searches only
# lib/aarch64-linux-gnu there), while the host's architecture-independent ones (Eigen3 in
# /usr/share/eigen3, CLI11 in /usr/share/cmake) are header-only and right for any target.
# GoogleTest: Debian's libgtest-dev is x86-64 only, so tests/ builds it from /usr/src/googletest
# (toolchains/googletest.cmake, decision 0001).
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
