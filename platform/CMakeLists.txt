# platform/: what touches the world. linux/ is SocketCAN (host and embedded Linux);
# cortex_m/ is the bare-metal board support.
if(MINORCTL_BARE_METAL)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/CMakeLists.txt)
    add_subdirectory(cortex_m)
  endif()
elseif(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/linux/CMakeLists.txt)
    add_subdirectory(linux)
  endif()
endif()
