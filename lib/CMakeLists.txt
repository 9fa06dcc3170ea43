# minorctl::core: header-only, standard C++ and Eigen only (no OS, no heap, no exceptions).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

add_library(minorctl_core INTERFACE)
add_library(minorctl::core ALIAS minorctl_core)
set_target_properties(minorctl_core PROPERTIES EXPORT_NAME core)
target_include_directories(minorctl_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(minorctl_core INTERFACE Eigen3::Eigen)
target_compile_features(minorctl_core INTERFACE cxx_std_20)

# minorctl::arms: the arm types the host programs share (minorctl/arms/compiled_arms.hpp), each
# compiled once here instead of in every program and test that uses it. Hosted builds only: an
# image includes the headers and instantiates what it needs.
if(NOT MINORCTL_BARE_METAL)
  # One library per arm type, so that a build for the planar arm alone (the aarch64 tier's
  # controller, MINORCTL_CTRL_SPATIAL=OFF) does not compile the 7-joint laws; minorctl::arms is both.
  add_library(minorctl_arms_planar3 STATIC arms/planar3.cpp)
  add_library(minorctl_arms_serial7 STATIC arms/serial7_position.cpp arms/serial7_pose.cpp)
  foreach(unit minorctl_arms_planar3 minorctl_arms_serial7)
    target_link_libraries(${unit} PUBLIC minorctl_core PRIVATE $<BUILD_INTERFACE:minorctl_policy>)
    # Line tables only where the build keeps debug information: the same code as -g (debug
    # information never changes what GCC generates) in less compile time, for the tree's heaviest units.
    target_compile_options(${unit} PRIVATE $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:RelWithDebInfo,Debug>>:-g1>)
  endforeach()
  add_library(minorctl::arms::planar3 ALIAS minorctl_arms_planar3)
  add_library(minorctl::arms::serial7 ALIAS minorctl_arms_serial7)
  add_library(minorctl_arms INTERFACE)
  target_link_libraries(minorctl_arms INTERFACE minorctl_arms_planar3 minorctl_arms_serial7)
  add_library(minorctl::arms ALIAS minorctl_arms)
  if(NOT MINORCTL_IS_TOP_LEVEL)
    # In another project (add_subdirectory: a user's, or tests/target/checks) only when linked.
    set_target_properties(minorctl_arms_planar3 minorctl_arms_serial7 PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()

if(MINORCTL_IS_TOP_LEVEL AND NOT MINORCTL_BARE_METAL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS minorctl_core EXPORT minorctlTargets)
  install(EXPORT minorctlTargets NAMESPACE minorctl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/minorctl)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/minorctlConfig.cmake.in
    ${PROJECT_BINARY_DIR}/minorctlConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/minorctl)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/minorctlConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/minorctlConfig.cmake ${PROJECT_BINARY_DIR}/minorctlConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/minorctl)
endif()
