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
  add_library(minorctl_arms STATIC arms/planar3.cpp arms/serial7_position.cpp arms/serial7_pose.cpp)
  add_library(minorctl::arms ALIAS minorctl_arms)
  set_target_properties(minorctl_arms PROPERTIES EXPORT_NAME arms)
  target_link_libraries(minorctl_arms PUBLIC minorctl_core PRIVATE $<BUILD_INTERFACE:minorctl_policy>)
  # Line tables only where the build keeps debug information: the same code as -g (debug
  # information never changes what GCC generates) in less compile time, for the tree's heaviest units.
  target_compile_options(minorctl_arms PRIVATE $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<CONFIG:RelWithDebInfo,Debug>>:-g1>)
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
