# Bare-metal board support for the Cortex-R5F of the Zynq UltraScale+ (QEMU xlnx-zcu102;
# tools/scripts/zynqmp-run runs an image): vectors, start-up and fault entries (src/startup.S,
# src/startup.cpp), the UART0 console and the semihosting exit (src/board.cpp), the memory map
# (zynqmp_r5.ld), the A53 release stub, and this board's own image (the CAN master). The runtime,
# printing, the shared firmware images and probes and the heap guard are platform/baremetal's.
# platform/ adds this directory for toolchains/cortex-r5f.cmake (MINORCTL_TARGET_BOARD zynqmp_r5).
# Decisions: docs/decisions/0001-bare-metal-build.md.
enable_language(ASM)  # startup.S: vectors and exception entries are ARM code

include(${CMAKE_CURRENT_SOURCE_DIR}/../baremetal/firmware.cmake)
# Where the A53 stub starts the R5: the image's first word (zynqmp_r5.ld asserts it).
set(MINORCTL_ZYNQMP_R5_ENTRY 0x00100000)
set(MINORCTL_ZYNQMP_R5_MPIDR 4)          # rpu-cpu[0], QEMU CPU index 4 with -smp 6
set(MINORCTL_ZYNQMP_A53_STUB_BASE 0x00080000)

# The board: vectors, start-up, console (write()/exit()), handlers; with the shared runtime.
minorctl_add_board(SOURCES src/startup.S src/startup.cpp src/board.cpp LINKER_SCRIPT zynqmp_r5.ld
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  LINK_OPTIONS -Wl,--defsym=__r5_entry=${MINORCTL_ZYNQMP_R5_ENTRY})
# The shared images; the Panda's instruction-counting image (the heaviest compile) only on request
# (`cmake --build build-r5f --target minorctl-stepcount-panda`): the target checks do not run it.
minorctl_add_firmware_images(HEAVY_EXCLUDE_FROM_ALL)

# The CAN master on the ZynqMP's CAN0 (firmware/can_master_main.cpp): the 3R arm's control step over
# the real controller's registers.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/can_master_main.cpp)
  minorctl_add_firmware(minorctl-can-master SOURCES firmware/can_master_main.cpp
    $<TARGET_OBJECTS:minorctl_control_step>)
  target_include_directories(minorctl-can-master PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
    ${MINORCTL_BAREMETAL_DIR}/firmware)
endif()

# The A53 stub that starts the R5 (src/a53_release.S). arm-none-eabi cannot assemble AArch64; Debian's
# binutils-aarch64-linux-gnu can. Without it the images still build, but zynqmp-run needs the stub.
find_program(MINORCTL_AARCH64_AS aarch64-linux-gnu-as)
find_program(MINORCTL_AARCH64_LD aarch64-linux-gnu-ld)
set(_a53_stub ${CMAKE_CURRENT_BINARY_DIR}/minorctl-a53-release.elf)
if(MINORCTL_AARCH64_AS AND MINORCTL_AARCH64_LD)
  set(_a53_object ${CMAKE_CURRENT_BINARY_DIR}/a53_release.o)
  add_custom_command(OUTPUT ${_a53_stub}
    COMMAND ${MINORCTL_AARCH64_AS} -o ${_a53_object} ${CMAKE_CURRENT_SOURCE_DIR}/src/a53_release.S
    COMMAND ${MINORCTL_AARCH64_LD} -static -nostdlib -Ttext=${MINORCTL_ZYNQMP_A53_STUB_BASE}
      --defsym=R5_ENTRY=${MINORCTL_ZYNQMP_R5_ENTRY} --defsym=R5_MPIDR=${MINORCTL_ZYNQMP_R5_MPIDR}
      -o ${_a53_stub} ${_a53_object}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/a53_release.S
    COMMENT "Assembling the A53 release stub minorctl-a53-release.elf" VERBATIM)
  add_custom_target(minorctl-a53-release ALL DEPENDS ${_a53_stub})
else()
  message(STATUS "minorctl: aarch64-linux-gnu-as/ld not found (Debian: binutils-aarch64-linux-gnu); "
                 "minorctl-a53-release.elf, which zynqmp-run needs to start the R5, is not built")
  set(_a53_stub "")
endif()

# What the target checks and tools/scripts/zynqmp-run need to know about this build.
minorctl_write_target_info(EXTRA "set(MINORCTL_ZYNQMP_A53_STUB \"${_a53_stub}\")\n")
