# Bare-metal board support and the firmware images for QEMU's MPS2 boards. platform/ adds this
# directory when CMAKE_SYSTEM_NAME is Generic (toolchains/cortex-m7.cmake, cortex-m4f.cmake).
# Decisions: docs/decisions/0001-bare-metal-build.md.
if(NOT DEFINED MINORCTL_TARGET_CORE OR NOT DEFINED MINORCTL_TARGET_SCALAR)
  message(FATAL_ERROR "platform/cortex_m needs a per-core toolchain file (toolchains/cortex-m7.cmake or cortex-m4f.cmake)")
endif()

option(MINORCTL_TARGET_NDEBUG "Compile the images with NDEBUG: asserts off (to measure their cost)" OFF)
set(MINORCTL_TARGET_STACK_BYTES 65536 CACHE STRING "Stack size of the images (top of RAM)")

# Asserts stay on in every build type: CMake's -DNDEBUG is removed from this directory's flags (all the
# compiled code of a bare-metal build lives here); MINORCTL_TARGET_NDEBUG puts it back on purpose.
foreach(lang C CXX)
  foreach(config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " CMAKE_${lang}_FLAGS_${config} "${CMAKE_${lang}_FLAGS_${config}}")
  endforeach()
endforeach()

# The board: start-up, vector table, semihosting, handlers. An OBJECT library, because nothing
# references the vector table and an archive member would be dropped.
add_library(minorctl_board OBJECT src/startup.cpp src/board.cpp src/print.cpp)
add_library(minorctl::board ALIAS minorctl_board)
target_include_directories(minorctl_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(minorctl_board PUBLIC minorctl::core PRIVATE minorctl_policy)
target_compile_definitions(minorctl_board PUBLIC
  MINORCTL_TARGET_SCALAR=${MINORCTL_TARGET_SCALAR}
  EIGEN_DONT_VECTORIZE  # no SIMD on Cortex-M anyway; said explicitly, as on the host comparison build
  $<$<BOOL:${MINORCTL_TARGET_NDEBUG}>:NDEBUG>)
set(MINORCTL_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
target_link_options(minorctl_board INTERFACE
  -T${MINORCTL_LINKER_SCRIPT} -Wl,--defsym=__stack_size=${MINORCTL_TARGET_STACK_BYTES})

# minorctl_add_firmware(<name> SOURCES ... [LIBS ...] [EXCLUDE_FROM_ALL]): one image
# <name>-<core>.elf with its map file, linked against the board, the core and the warning policy.
function(minorctl_add_firmware name)
  cmake_parse_arguments(F "EXCLUDE_FROM_ALL" "" "SOURCES;LIBS" ${ARGN})
  set(exclude "")
  if(F_EXCLUDE_FROM_ALL)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${name} ${exclude} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${name}-${MINORCTL_TARGET_CORE} SUFFIX .elf
    LINK_DEPENDS ${MINORCTL_LINKER_SCRIPT})
  target_link_libraries(${name} PRIVATE minorctl::board minorctl::core minorctl_policy ${F_LIBS})
  target_link_options(${name} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}-${MINORCTL_TARGET_CORE}.map)
  if(CMAKE_SIZE)
    add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
  endif()
endfunction()

minorctl_add_firmware(minorctl-smoke SOURCES firmware/smoke_main.cpp)

# The control step in a translation unit of its own (firmware/control_step.hpp), shared by the
# experiment image and the instruction-counting image. -fstack-usage writes control_step.cpp.su and
# -fcallgraph-info=su control_step.cpp.ci next to the object: tools/scripts/embedded-costs reads them.
add_library(minorctl_control_step OBJECT firmware/control_step.cpp)
target_link_libraries(minorctl_control_step PUBLIC minorctl::core PRIVATE minorctl_policy)
target_include_directories(minorctl_control_step PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(minorctl_control_step PUBLIC
  MINORCTL_TARGET_SCALAR=${MINORCTL_TARGET_SCALAR} EIGEN_DONT_VECTORIZE
  $<$<BOOL:${MINORCTL_TARGET_NDEBUG}>:NDEBUG>)
target_compile_options(minorctl_control_step PRIVATE -fstack-usage -fcallgraph-info=su)
# The same for the Panda's pose task (firmware/panda_step.hpp): AnyLaw<SerialArm<7, 6>>.
add_library(minorctl_panda_step OBJECT firmware/panda_step.cpp)
target_link_libraries(minorctl_panda_step PUBLIC minorctl::core PRIVATE minorctl_policy)
target_include_directories(minorctl_panda_step PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(minorctl_panda_step PUBLIC
  MINORCTL_TARGET_SCALAR=${MINORCTL_TARGET_SCALAR} EIGEN_DONT_VECTORIZE
  $<$<BOOL:${MINORCTL_TARGET_NDEBUG}>:NDEBUG>)
target_compile_options(minorctl_panda_step PRIVATE -fstack-usage -fcallgraph-info=su)
# The paper's experiment in closed loop over CiA 402 frames on the loopback bus (firmware/closed_loop.hpp).
minorctl_add_firmware(minorctl-experiment SOURCES firmware/experiment_main.cpp $<TARGET_OBJECTS:minorctl_control_step>)
# Instruction counting (tools/scripts/embedded-costs): N control steps of each law between markers.
set(MINORCTL_STEPCOUNT_STEPS 10 CACHE STRING "Control steps per law counted by the instruction-counting image")
minorctl_add_firmware(minorctl-stepcount SOURCES firmware/stepcount_main.cpp $<TARGET_OBJECTS:minorctl_control_step>)
target_compile_definitions(minorctl-stepcount PRIVATE MINORCTL_STEPCOUNT_STEPS=${MINORCTL_STEPCOUNT_STEPS})
# The same counting for the Panda's pose task (models::panda_scenario<6>()), with the stack of each step.
minorctl_add_firmware(minorctl-stepcount-panda SOURCES firmware/stepcount_panda_main.cpp
  $<TARGET_OBJECTS:minorctl_panda_step>)
target_compile_definitions(minorctl-stepcount-panda PRIVATE MINORCTL_STEPCOUNT_STEPS=${MINORCTL_STEPCOUNT_STEPS})
# Is newlib's libm bit-identical to the host's for the functions the core calls? (docs/embedded.md)
minorctl_add_firmware(minorctl-probe-libm SOURCES probes/libm_probe.cpp)
if(NOT MINORCTL_TARGET_NDEBUG)
  minorctl_add_firmware(minorctl-probe-assert SOURCES probes/assert_probe.cpp)
endif()
minorctl_add_firmware(minorctl-probe-fault SOURCES probes/fault_probe.cpp)
# Must fail to link (heap guard): built only by the target checks, never by `all`.
foreach(probe new malloc printf)
  minorctl_add_firmware(minorctl-probe-alloc-${probe} EXCLUDE_FROM_ALL SOURCES probes/alloc_${probe}.cpp)
endforeach()

# What the target checks (tests/target/checks) need to know about this build.
set(_images "minorctl-smoke;minorctl-probe-fault;minorctl-experiment;minorctl-stepcount;minorctl-stepcount-panda;minorctl-probe-libm")
if(NOT MINORCTL_TARGET_NDEBUG)
  list(APPEND _images minorctl-probe-assert)
endif()
set(_info "# Generated by platform/cortex_m/CMakeLists.txt\n")
string(APPEND _info "set(MINORCTL_TARGET_CORE ${MINORCTL_TARGET_CORE})\n")
string(APPEND _info "set(MINORCTL_TARGET_SCALAR ${MINORCTL_TARGET_SCALAR})\n")
string(APPEND _info "set(MINORCTL_QEMU_MACHINE ${MINORCTL_QEMU_MACHINE})\n")
string(APPEND _info "set(MINORCTL_TARGET_NDEBUG ${MINORCTL_TARGET_NDEBUG})\n")
string(APPEND _info "set(MINORCTL_TARGET_NM \"${CMAKE_NM}\")\n")
string(APPEND _info "set(MINORCTL_TARGET_SIZE \"${CMAKE_SIZE}\")\n")
string(APPEND _info "set(MINORCTL_TARGET_BUILD_DIR \"${CMAKE_BINARY_DIR}\")\n")
string(APPEND _info "set(MINORCTL_STEPCOUNT_STEPS ${MINORCTL_STEPCOUNT_STEPS})\n")
foreach(image IN LISTS _images)
  string(REPLACE "-" "_" var ${image})
  string(APPEND _info "set(MINORCTL_IMAGE_${var} \"$<TARGET_FILE:${image}>\")\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/minorctl-target-info.cmake CONTENT "${_info}")
