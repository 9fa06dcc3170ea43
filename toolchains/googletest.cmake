# GoogleTest for a cross build (included by tests/CMakeLists.txt when CMAKE_CROSSCOMPILING).
# A target build of GoogleTest is used if the toolchain's root has one (e.g. libgtest-dev:arm64 after
# dpkg --add-architecture arm64); otherwise it is built here from the sources Debian's googletest
# package ships in /usr/src/googletest, for the target, as part of this build. Decision 0001.
find_package(GTest QUIET)
if(NOT GTest_FOUND)
  set(MINORCTL_GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest sources for cross builds")
  if(NOT EXISTS ${MINORCTL_GOOGLETEST_SOURCE_DIR}/CMakeLists.txt)
    message(FATAL_ERROR "No GoogleTest for ${CMAKE_SYSTEM_PROCESSOR}: install Debian's googletest package "
      "(sources in /usr/src/googletest) or set MINORCTL_GOOGLETEST_SOURCE_DIR")
  endif()
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
  # GoogleTest's own code is not held to the project's warning policy.
  add_subdirectory(${MINORCTL_GOOGLETEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/_deps/googletest EXCLUDE_FROM_ALL)
  message(STATUS "GoogleTest: built from ${MINORCTL_GOOGLETEST_SOURCE_DIR} for ${CMAKE_SYSTEM_PROCESSOR}")
endif()
