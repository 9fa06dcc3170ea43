cmake_minimum_required(VERSION 3.20)
project(minorctl VERSION 0.1.0 LANGUAGES CXX C)

# A bare-metal toolchain (CMAKE_SYSTEM_NAME Generic) builds only the core and the
# board support; everything that needs an OS is left out automatically.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(MINORCTL_BARE_METAL ON)
else()
  set(MINORCTL_BARE_METAL OFF)
endif()

set(MINORCTL_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MINORCTL_IS_TOP_LEVEL ON)
endif()

include(CMakeDependentOption)
cmake_dependent_option(MINORCTL_BUILD_TESTS "Build the GoogleTest suite" ON
  "MINORCTL_IS_TOP_LEVEL;NOT MINORCTL_BARE_METAL" OFF)
cmake_dependent_option(MINORCTL_BUILD_TOOLS "Build the host programs" ON
  "MINORCTL_IS_TOP_LEVEL;NOT MINORCTL_BARE_METAL" OFF)
cmake_dependent_option(MINORCTL_BUILD_BENCH "Build the Google Benchmark suite" ON
  "MINORCTL_IS_TOP_LEVEL;NOT MINORCTL_BARE_METAL" OFF)
option(MINORCTL_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
option(MINORCTL_WERROR "Treat warnings as errors" ON)
# Sanitizers for the project's own targets (GCC/Clang -fsanitize list, e.g. "address,undefined"
# or "thread"); the sanitizer tier of tools/scripts/run-tests sets it. Empty: none.
set(MINORCTL_SANITIZE "" CACHE STRING "Sanitizers for the project's targets (address,undefined | thread)")

if(NOT CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Compile policy of the project's own targets lives on an INTERFACE target, not in global flags.
add_library(minorctl_policy INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(minorctl_policy INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<BOOL:${MINORCTL_WERROR}>:-Werror>)
  if(MINORCTL_SANITIZE)
    # Every finding is fatal (no recovery), so a test that provokes one fails.
    target_compile_options(minorctl_policy INTERFACE -fsanitize=${MINORCTL_SANITIZE} -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
    target_link_options(minorctl_policy INTERFACE -fsanitize=${MINORCTL_SANITIZE})
  endif()
endif()

add_subdirectory(lib)
add_subdirectory(platform)

if(MINORCTL_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(MINORCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MINORCTL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
