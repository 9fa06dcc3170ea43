find_package(CLI11 REQUIRED)
add_executable(minorctl-sim main.cpp)
target_link_libraries(minorctl-sim PRIVATE minorctl::core minorctl_tools_common minorctl_policy CLI11::CLI11)
install(TARGETS minorctl-sim)
