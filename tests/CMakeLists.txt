if(CMAKE_CROSSCOMPILING)
  include(${PROJECT_SOURCE_DIR}/toolchains/googletest.cmake)  # aarch64: no target libgtest in Debian
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# minorctl_add_test(<name> LABEL <label> SOURCES ...): one GoogleTest binary, its tests
# registered with CTest under a label (unit, sim, hil, target).
# Every test binary at -O1 with line tables only (-g1): the tests instantiate Eigen-heavy templates
# for several arms, tasks and both scalar types, and their compile time is the largest part of CI's.
# -O1 -g1 compiles a typical test in about 55 % of -O2 -g's time (tests/canopen/cia402_bus_test.cpp:
# 6.8 s against 12.0 s with g++ 12), the results are the same IEEE arithmetic (no -ffast-math at any
# level), and line tables keep usable backtraces; a failing test is debugged by rebuilding with -g.
# The programs (minorctl-ctrl, -plant, the images, the benchmarks) keep the build type's optimisation.
function(minorctl_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE minorctl::core minorctl_policy GTest::gtest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1 -O1>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${T_LABEL} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

# Helpers shared by the tests of several areas (tests/support: the DBC reader): #include "support/...".
add_library(minorctl_test_support INTERFACE)
target_include_directories(minorctl_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

foreach(area support core can canopen bus odrive mit plant engine supervision socketcan hil target zynqmp fuzz tools urdf)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
