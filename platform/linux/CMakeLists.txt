# minorctl::socketcan: the Linux SocketCAN transport (a CAN_RAW socket behind minorctl::can::Transport).
add_library(minorctl_socketcan STATIC src/socketcan.cpp src/socketcan_set.cpp)
add_library(minorctl::socketcan ALIAS minorctl_socketcan)
set_target_properties(minorctl_socketcan PROPERTIES EXPORT_NAME socketcan)
target_include_directories(minorctl_socketcan PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(minorctl_socketcan PUBLIC minorctl::core PRIVATE minorctl_policy)
target_compile_features(minorctl_socketcan PUBLIC cxx_std_20)
