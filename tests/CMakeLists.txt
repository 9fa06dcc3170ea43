if(CMAKE_CROSSCOMPILING)
  include(${PROJECT_SOURCE_DIR}/toolchains/googletest.cmake)  # aarch64: no target libgtest in Debian
else()
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

# minorctl_add_test(<name> LABEL <label> SOURCES ...): one GoogleTest binary, its tests
# registered with CTest under a label (unit, sim, hil, target).
function(minorctl_add_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE minorctl::core minorctl_policy GTest::gtest_main ${T_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${T_LABEL} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()

# Helpers shared by the tests of several areas (tests/support: the DBC reader): #include "support/...".
add_library(minorctl_test_support INTERFACE)
target_include_directories(minorctl_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

foreach(area support core can canopen bus odrive mit plant supervision socketcan hil target zynqmp fuzz tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
