# Bare-metal board support for QEMU's MPS2 boards (an500 = Cortex-M7, an386 = Cortex-M4F): start-up,
# vector table and fault handlers (src/startup.cpp), write()/exit() over semihosting (src/board.cpp) and
# the memory map (mps2.ld). Everything board-neutral (runtime, printing, the firmware images and probes,
# the heap guard) is platform/baremetal's. platform/ adds this directory for the toolchain files
# toolchains/cortex-m7.cmake and cortex-m4f.cmake (MINORCTL_TARGET_BOARD mps2).
# Decisions: docs/decisions/0001-bare-metal-build.md.
include(${CMAKE_CURRENT_SOURCE_DIR}/../baremetal/firmware.cmake)

minorctl_add_board(SOURCES src/startup.cpp src/board.cpp LINKER_SCRIPT mps2.ld)
minorctl_add_firmware_images()
minorctl_write_target_info()
