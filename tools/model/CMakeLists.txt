# minorctl-model: a host code generator and model inspector (URDF -> model header, --eval, --minors).
# Not built by cross builds: it runs on the build machine, and urdfdom is a host library.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND OR NOT TARGET minorctl_urdf)
  message(STATUS "minorctl-model left out: needs liburdfdom-dev and nlohmann-json3-dev (tools/scripts/deps.sh)")
  return()
endif()
add_executable(minorctl-model main.cpp)
target_link_libraries(minorctl-model PRIVATE minorctl::core minorctl_tools_common minorctl_policy CLI11::CLI11 nlohmann_json::nlohmann_json
  minorctl_urdf)
# Line tables only and -O1, as minorctl-sim: the dispatch over N = 4..8 instantiates the spatial
# model five times, the second heaviest compile of the tree at -O2 -g, for a tool whose runs take
# milliseconds. The arithmetic is the same IEEE arithmetic at any -O level (no -ffast-math).
target_compile_options(minorctl-model PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1 -O1>)
install(TARGETS minorctl-model)
