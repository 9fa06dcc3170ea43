# URDF chains as the library's SerialChain (minorctl-model's headers, --urdf at run time) and as
# MuJoCo models (the plant's second engine). A host library: urdfdom is not built for targets.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(urdfdom QUIET)  # Debian 12: liburdfdom-dev 3.0, CMake config with urdfdom:: targets
if(NOT urdfdom_FOUND)
  message(STATUS "minorctl_urdf left out: needs liburdfdom-dev (tools/scripts/deps.sh)")
  return()
endif()
add_library(minorctl_urdf STATIC urdf_chain.cpp)
target_include_directories(minorctl_urdf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(minorctl_urdf PUBLIC minorctl::core minorctl_tools_common PRIVATE minorctl_policy urdfdom::urdfdom_model)
set_target_properties(minorctl_urdf PROPERTIES POSITION_INDEPENDENT_CODE ON)
