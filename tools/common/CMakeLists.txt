# Shared by the host programs: run records (CSV columns, summary) and scenario flags.
add_library(minorctl_tools_common INTERFACE)
target_include_directories(minorctl_tools_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(minorctl_tools_common INTERFACE minorctl::core)
