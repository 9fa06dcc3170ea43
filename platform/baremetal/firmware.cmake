# What every bare-metal board shares (platform/cortex_m: QEMU's MPS2 Cortex-M7/M4F; platform/zynqmp: the
# ZynqMP's Cortex-R5F): the board runtime, the firmware images and the facts the target checks read.
# A board's CMakeLists.txt include()s this file, so that every target below lives in the board's
# directory (build-<core>/platform/<board>/), then calls:
#   minorctl_add_board(SOURCES <start-up, vectors, write()/exit()...> LINKER_SCRIPT <script>
#                      [INCLUDE_DIRS ...] [LINK_OPTIONS ...])
#   minorctl_add_firmware_images([HEAVY_EXCLUDE_FROM_ALL])   # the images of platform/baremetal/firmware, probes
#   minorctl_write_target_info([EXTRA <cmake text>])         # build-<core>/minorctl-target-info.cmake
# Decisions: docs/decisions/0001-bare-metal-build.md.
if(NOT DEFINED MINORCTL_TARGET_CORE OR NOT DEFINED MINORCTL_TARGET_SCALAR)
  message(FATAL_ERROR "a bare-metal build needs a per-core toolchain file (toolchains/cortex-m7.cmake, "
                      "cortex-m4f.cmake or cortex-r5f.cmake)")
endif()
set(MINORCTL_BAREMETAL_DIR ${CMAKE_CURRENT_LIST_DIR})

option(MINORCTL_TARGET_NDEBUG "Compile the images with NDEBUG: asserts off (to measure their cost)" OFF)
set(MINORCTL_TARGET_STACK_BYTES 65536 CACHE STRING "Stack size of the images (the stack the firmware runs on)")
set(MINORCTL_STEPCOUNT_STEPS 10 CACHE STRING "Control steps per law counted by the instruction-counting image")

# Asserts stay on in every build type: CMake's -DNDEBUG is removed from the board directory's flags (all
# the compiled code of a bare-metal build lives there); MINORCTL_TARGET_NDEBUG puts it back on purpose.
foreach(lang C CXX)
  foreach(config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " CMAKE_${lang}_FLAGS_${config} "${CMAKE_${lang}_FLAGS_${config}}")
  endforeach()
endforeach()

set(MINORCTL_TARGET_DEFINITIONS MINORCTL_TARGET_SCALAR=${MINORCTL_TARGET_SCALAR}
  EIGEN_DONT_VECTORIZE  # no SIMD Eigen uses on these cores anyway; said explicitly, as on the host comparison build
  $<$<BOOL:${MINORCTL_TARGET_NDEBUG}>:NDEBUG>)

# minorctl_add_board(SOURCES ... LINKER_SCRIPT <script> [INCLUDE_DIRS ...] [LINK_OPTIONS ...]): the
# board, minorctl::board, = the board's sources + the shared runtime (src/runtime.cpp) and printing
# (src/print.cpp). An OBJECT library, because nothing references the vector table and an archive
# member would be dropped. The linker script INCLUDEs heap_guard.ld, found through -L.
function(minorctl_add_board)
  cmake_parse_arguments(B "" "LINKER_SCRIPT" "SOURCES;INCLUDE_DIRS;LINK_OPTIONS" ${ARGN})
  add_library(minorctl_board OBJECT ${B_SOURCES} ${MINORCTL_BAREMETAL_DIR}/src/runtime.cpp
    ${MINORCTL_BAREMETAL_DIR}/src/print.cpp)
  add_library(minorctl::board ALIAS minorctl_board)
  target_include_directories(minorctl_board PUBLIC ${B_INCLUDE_DIRS} ${MINORCTL_BAREMETAL_DIR}/include)
  target_link_libraries(minorctl_board PUBLIC minorctl::core PRIVATE minorctl_policy)
  target_compile_definitions(minorctl_board PUBLIC ${MINORCTL_TARGET_DEFINITIONS})
  get_filename_component(script ${B_LINKER_SCRIPT} ABSOLUTE)
  target_link_options(minorctl_board INTERFACE -T${script} -L${MINORCTL_BAREMETAL_DIR}
    -Wl,--defsym=__stack_size=${MINORCTL_TARGET_STACK_BYTES} ${B_LINK_OPTIONS})
  set(MINORCTL_LINKER_SCRIPTS ${script} ${MINORCTL_BAREMETAL_DIR}/heap_guard.ld PARENT_SCOPE)
endfunction()

# minorctl_add_firmware(<name> SOURCES ... [LIBS ...] [EXCLUDE_FROM_ALL]): one image
# <name>-<core>.elf with its map file, linked against the board, the core and the warning policy.
# Images built by `all` are listed in minorctl-target-info.cmake (minorctl_write_target_info).
function(minorctl_add_firmware name)
  cmake_parse_arguments(F "EXCLUDE_FROM_ALL" "" "SOURCES;LIBS" ${ARGN})
  set(exclude "")
  if(F_EXCLUDE_FROM_ALL)
    set(exclude EXCLUDE_FROM_ALL)
  else()
    set_property(DIRECTORY APPEND PROPERTY MINORCTL_FIRMWARE_IMAGES ${name})
  endif()
  add_executable(${name} ${exclude} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME ${name}-${MINORCTL_TARGET_CORE} SUFFIX .elf
    LINK_DEPENDS "${MINORCTL_LINKER_SCRIPTS}")
  target_link_libraries(${name} PRIVATE minorctl::board minorctl::core minorctl_policy ${F_LIBS})
  target_link_options(${name} PRIVATE -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}-${MINORCTL_TARGET_CORE}.map)
  if(CMAKE_SIZE)
    add_custom_command(TARGET ${name} POST_BUILD COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
  endif()
endfunction()

# minorctl_add_firmware_images([HEAVY_EXCLUDE_FROM_ALL]): the images of firmware/ and probes/.
# HEAVY_EXCLUDE_FROM_ALL leaves the Panda's instruction-counting image (and its step, the heaviest
# compile of a bare-metal build) out of `all`: for a board whose checks do not run it.
function(minorctl_add_firmware_images)
  cmake_parse_arguments(I "HEAVY_EXCLUDE_FROM_ALL" "" "" ${ARGN})
  set(heavy "")
  if(I_HEAVY_EXCLUDE_FROM_ALL)
    set(heavy EXCLUDE_FROM_ALL)
  endif()
  set(firmware ${MINORCTL_BAREMETAL_DIR}/firmware)
  set(probes ${MINORCTL_BAREMETAL_DIR}/probes)
  minorctl_add_firmware(minorctl-smoke SOURCES ${firmware}/smoke_main.cpp)

  # The control steps in translation units of their own (firmware/control_step.hpp: the 3R arm's
  # law, shared by the experiment and the instruction-counting image; firmware/panda_step.hpp: the
  # Panda's pose task, AnyLaw<SerialArm<7, 6>>). -fstack-usage writes <step>.cpp.su and
  # -fcallgraph-info=su <step>.cpp.ci next to the object: tools/scripts/embedded-costs reads them.
  foreach(step control_step panda_step)
    set(exclude "")
    if(step STREQUAL "panda_step")
      set(exclude ${heavy})
    endif()
    add_library(minorctl_${step} OBJECT ${exclude} ${firmware}/${step}.cpp)
    target_link_libraries(minorctl_${step} PUBLIC minorctl::core PRIVATE minorctl_policy)
    target_include_directories(minorctl_${step} PUBLIC ${MINORCTL_BAREMETAL_DIR}/include)
    target_compile_definitions(minorctl_${step} PUBLIC ${MINORCTL_TARGET_DEFINITIONS})
    target_compile_options(minorctl_${step} PRIVATE -fstack-usage -fcallgraph-info=su)
  endforeach()
  # The paper's experiment in closed loop over CiA 402 frames on the loopback bus (firmware/closed_loop.hpp).
  minorctl_add_firmware(minorctl-experiment SOURCES ${firmware}/experiment_main.cpp
    $<TARGET_OBJECTS:minorctl_control_step>)
  # Instruction counting (tools/scripts/embedded-costs): N control steps of each law between markers.
  minorctl_add_firmware(minorctl-stepcount SOURCES ${firmware}/stepcount_main.cpp
    $<TARGET_OBJECTS:minorctl_control_step>)
  target_compile_definitions(minorctl-stepcount PRIVATE MINORCTL_STEPCOUNT_STEPS=${MINORCTL_STEPCOUNT_STEPS})
  # The same counting for the Panda's pose task (models::panda_scenario<6>()), with the stack of each step.
  minorctl_add_firmware(minorctl-stepcount-panda ${heavy} SOURCES ${firmware}/stepcount_panda_main.cpp
    $<TARGET_OBJECTS:minorctl_panda_step>)
  target_compile_definitions(minorctl-stepcount-panda PRIVATE MINORCTL_STEPCOUNT_STEPS=${MINORCTL_STEPCOUNT_STEPS})
  # Is newlib's libm bit-identical to the host's for the functions the core calls? (docs/embedded.md)
  minorctl_add_firmware(minorctl-probe-libm SOURCES ${probes}/libm_probe.cpp)
  if(NOT MINORCTL_TARGET_NDEBUG)
    minorctl_add_firmware(minorctl-probe-assert SOURCES ${probes}/assert_probe.cpp)
  endif()
  minorctl_add_firmware(minorctl-probe-fault SOURCES ${probes}/fault_probe.cpp)
  # Must fail to link (heap guard): built only by the target checks, never by `all`.
  foreach(probe new malloc printf)
    minorctl_add_firmware(minorctl-probe-alloc-${probe} EXCLUDE_FROM_ALL SOURCES ${probes}/alloc_${probe}.cpp)
  endforeach()
endfunction()

# minorctl_write_target_info([EXTRA <text>]): what the target checks (tests/target/checks) need to know
# about this build, in build-<core>/minorctl-target-info.cmake: the core, scalar, board, QEMU machine,
# tools, and MINORCTL_IMAGE_<name> for every image `all` builds. EXTRA is appended as is.
function(minorctl_write_target_info)
  cmake_parse_arguments(T "" "EXTRA" "" ${ARGN})
  get_property(images DIRECTORY PROPERTY MINORCTL_FIRMWARE_IMAGES)
  set(info "# Generated by platform/baremetal/firmware.cmake\n")
  string(APPEND info "set(MINORCTL_TARGET_CORE ${MINORCTL_TARGET_CORE})\n")
  string(APPEND info "set(MINORCTL_TARGET_SCALAR ${MINORCTL_TARGET_SCALAR})\n")
  string(APPEND info "set(MINORCTL_TARGET_BOARD ${MINORCTL_TARGET_BOARD})\n")
  string(APPEND info "set(MINORCTL_QEMU_MACHINE ${MINORCTL_QEMU_MACHINE})\n")
  string(APPEND info "set(MINORCTL_TARGET_NDEBUG ${MINORCTL_TARGET_NDEBUG})\n")
  string(APPEND info "set(MINORCTL_TARGET_NM \"${CMAKE_NM}\")\n")
  string(APPEND info "set(MINORCTL_TARGET_SIZE \"${CMAKE_SIZE}\")\n")
  string(APPEND info "set(MINORCTL_TARGET_BUILD_DIR \"${CMAKE_BINARY_DIR}\")\n")
  string(APPEND info "set(MINORCTL_TARGET_IMAGE_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")\n")
  string(APPEND info "set(MINORCTL_STEPCOUNT_STEPS ${MINORCTL_STEPCOUNT_STEPS})\n")
  foreach(image IN LISTS images)
    string(REPLACE "-" "_" var ${image})
    string(APPEND info "set(MINORCTL_IMAGE_${var} \"$<TARGET_FILE:${image}>\")\n")
  endforeach()
  string(APPEND info "${T_EXTRA}")
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/minorctl-target-info.cmake CONTENT "${info}")
endfunction()
