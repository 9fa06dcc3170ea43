# The benchmark suite (issue 6). Included by bench/CMakeLists.txt.
#
#   minorctl-bench        Google Benchmark: every part and step, the N and (N, M) scaling, the spatial
#                         arms (Step/<law>/<scalar>/panda, .../iiwa14-position) and, when KDL is
#                         installed, the KDL peers Peer/KDL/proposed/double/{3,panda,iiwa14-position}.
#   minorctl-bench-steps  a plain driver, `minorctl-bench-steps <what> <scalar> <arm> <iterations>`,
#                         run under callgrind by tools/scripts/bench-instructions.
#
# Flags: tools/scripts/run-benchmarks configures CMAKE_BUILD_TYPE=Release with
# CMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" and no -march, so the numbers are for the generic x86-64
# (SSE2) code a distribution would ship, not for this machine's AVX-512.
find_package(benchmark REQUIRED)  # Debian: libbenchmark-dev
find_package(orocos_kdl QUIET)    # Debian: liborocos-kdl-dev; the peer is built only when found

if(NOT CMAKE_BUILD_TYPE STREQUAL "Release")
  message(STATUS "minorctl bench: CMAKE_BUILD_TYPE is '${CMAKE_BUILD_TYPE}'; timings are meaningful "
                 "only in Release (tools/scripts/run-benchmarks configures build-bench that way)")
endif()

set(MINORCTL_BENCH_HAVE_KDL OFF)
if(orocos_kdl_FOUND)
  find_library(MINORCTL_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl)
  find_path(MINORCTL_KDL_INCLUDE_DIR kdl/chaindynparam.hpp HINTS ${orocos_kdl_INCLUDE_DIRS})
  if(MINORCTL_KDL_LIBRARY AND MINORCTL_KDL_INCLUDE_DIR)
    set(MINORCTL_BENCH_HAVE_KDL ON)
  endif()
endif()
message(STATUS "minorctl bench: KDL peer ${MINORCTL_BENCH_HAVE_KDL}")

add_executable(minorctl-bench
  ${CMAKE_CURRENT_LIST_DIR}/bench_main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_core.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_minors.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_peer_kdl.cpp)
target_link_libraries(minorctl-bench PRIVATE minorctl::core minorctl_policy benchmark::benchmark)
add_executable(minorctl-bench-steps ${CMAKE_CURRENT_LIST_DIR}/steps_driver.cpp)
target_link_libraries(minorctl-bench-steps PRIVATE minorctl::core minorctl_policy)

# bench_chain.cpp (minorctl-bench) and steps_chain.cpp (minorctl-bench-steps) once per (scalar, N):
# the double chains of the scaling and the float 3R arm, so they build in parallel, in bounded memory.
set(_minorctl_chains double:3 double:4 double:5 double:6 double:7 double:8 float:3)
foreach(chain ${_minorctl_chains})
  string(REPLACE ":" ";" _parts ${chain})
  list(GET _parts 0 _scalar)
  list(GET _parts 1 _n)
  foreach(_kind bench steps)
    set(_lib minorctl_${_kind}_chain_${_scalar}_${_n})
    if(_kind STREQUAL "bench")
      add_library(${_lib} OBJECT ${CMAKE_CURRENT_LIST_DIR}/bench_chain.cpp)
      target_link_libraries(${_lib} PRIVATE benchmark::benchmark)
      target_link_libraries(minorctl-bench PRIVATE ${_lib})
    else()
      add_library(${_lib} OBJECT ${CMAKE_CURRENT_LIST_DIR}/steps_chain.cpp)
      target_link_libraries(minorctl-bench-steps PRIVATE ${_lib})
    endif()
    target_compile_definitions(${_lib} PRIVATE MINORCTL_BENCH_SCALAR=${_scalar} MINORCTL_BENCH_N=${_n})
    target_include_directories(${_lib} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
    target_link_libraries(${_lib} PRIVATE minorctl::core minorctl_policy)
  endforeach()
endforeach()

# bench_spatial.cpp and steps_spatial.cpp once per (scalar, spatial arm of fixtures.hpp).
set(_minorctl_spatial double:PandaPose float:PandaPose double:Iiwa14Position)
foreach(arm ${_minorctl_spatial})
  string(REPLACE ":" ";" _parts ${arm})
  list(GET _parts 0 _scalar)
  list(GET _parts 1 _tag)
  foreach(_kind bench steps)
    set(_lib minorctl_${_kind}_spatial_${_scalar}_${_tag})
    if(_kind STREQUAL "bench")
      add_library(${_lib} OBJECT ${CMAKE_CURRENT_LIST_DIR}/bench_spatial.cpp)
      target_link_libraries(${_lib} PRIVATE benchmark::benchmark)
      target_link_libraries(minorctl-bench PRIVATE ${_lib})
    else()
      add_library(${_lib} OBJECT ${CMAKE_CURRENT_LIST_DIR}/steps_spatial.cpp)
      target_link_libraries(minorctl-bench-steps PRIVATE ${_lib})
    endif()
    target_compile_definitions(${_lib} PRIVATE MINORCTL_BENCH_SCALAR=${_scalar} MINORCTL_BENCH_ARM=${_tag})
    target_include_directories(${_lib} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
    target_link_libraries(${_lib} PRIVATE minorctl::core minorctl_policy)
  endforeach()
endforeach()

foreach(t minorctl-bench minorctl-bench-steps)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  if(MINORCTL_BENCH_HAVE_KDL)
    target_compile_definitions(${t} PRIVATE MINORCTL_BENCH_HAVE_KDL=1)
    target_include_directories(${t} SYSTEM PRIVATE ${MINORCTL_KDL_INCLUDE_DIR})
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/tools/common/include)  # kdl_chain.hpp
    target_link_libraries(${t} PRIVATE ${MINORCTL_KDL_LIBRARY})
  endif()
endforeach()
