# URDF chains as the library's SerialChain (minorctl-model's headers, --urdf at run time) and as
# MuJoCo models (the plant's second engine). A host library: urdfdom is not built for targets.
# minorctl_urdf_arm (read_arm.hpp: --urdf in minorctl-sim, -plant, -ctrl) exists in every build;
# without urdfdom it is read_arm_absent.cpp, which says so at --urdf.
if(NOT CMAKE_CROSSCOMPILING)
  find_package(urdfdom QUIET)  # Debian 12: liburdfdom-dev 3.0, CMake config with urdfdom:: targets
endif()
if(NOT urdfdom_FOUND)
  if(NOT CMAKE_CROSSCOMPILING)
    message(STATUS "minorctl_urdf left out: needs liburdfdom-dev (tools/scripts/deps.sh)")
  endif()
  add_library(minorctl_urdf_arm STATIC read_arm_absent.cpp)
  target_include_directories(minorctl_urdf_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(minorctl_urdf_arm PUBLIC minorctl_tools_common PRIVATE minorctl_policy)
  return()
endif()
add_library(minorctl_urdf STATIC urdf_chain.cpp)
target_include_directories(minorctl_urdf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(minorctl_urdf PUBLIC minorctl::core minorctl_tools_common PRIVATE minorctl_policy urdfdom::urdfdom_model)
set_target_properties(minorctl_urdf PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(minorctl_urdf_arm STATIC read_arm.cpp)
target_link_libraries(minorctl_urdf_arm PUBLIC minorctl_urdf PRIVATE minorctl_policy)
