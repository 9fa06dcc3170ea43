# platform/: what touches the world. linux/ is SocketCAN (host and embedded Linux); cortex_m/ is the
# bare-metal board support of QEMU's MPS2 boards (Cortex-M7/M4F), zynqmp/ that of the Zynq
# UltraScale+ RPU (Cortex-R5F). The per-core toolchain file names the board (MINORCTL_TARGET_BOARD).
# baremetal/ is what both bare-metal boards share (the runtime, the firmware images, probes and the
# heap guard); each board's CMakeLists.txt includes baremetal/firmware.cmake.
if(MINORCTL_BARE_METAL)
  if(NOT DEFINED MINORCTL_TARGET_BOARD)
    set(MINORCTL_TARGET_BOARD mps2)
  endif()
  if(MINORCTL_TARGET_BOARD STREQUAL "zynqmp_r5")
    set(_board_dir zynqmp)
  else()
    set(_board_dir cortex_m)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_board_dir}/CMakeLists.txt)
    add_subdirectory(${_board_dir})
  endif()
elseif(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/linux/CMakeLists.txt)
    add_subdirectory(linux)
  endif()
endif()
