find_package(CLI11 REQUIRED)
add_executable(minorctl-plant main.cpp)
target_link_libraries(minorctl-plant PRIVATE minorctl::core minorctl::socketcan minorctl_tools_common minorctl_engine minorctl_urdf_arm minorctl_policy CLI11::CLI11)
install(TARGETS minorctl-plant)
