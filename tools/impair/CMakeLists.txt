find_package(CLI11 REQUIRED)
add_executable(minorctl-impair main.cpp)
target_link_libraries(minorctl-impair PRIVATE minorctl::core minorctl::socketcan minorctl_tools_common minorctl_policy CLI11::CLI11)
install(TARGETS minorctl-impair)
