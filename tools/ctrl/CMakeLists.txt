find_package(CLI11 REQUIRED)
add_executable(minorctl-ctrl main.cpp run_planar3.cpp run_serial7_m3.cpp run_serial7_m6.cpp)
target_link_libraries(minorctl-ctrl PRIVATE minorctl::core minorctl::socketcan minorctl_tools_common minorctl_policy CLI11::CLI11)
install(TARGETS minorctl-ctrl)
