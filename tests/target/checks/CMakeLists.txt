# Target checks (CTest label "target"): run the Cortex-M images under qemu-system-arm and the
# Cortex-R5F images under qemu-system-aarch64 (tools/scripts/zynqmp-run), prove the heap guard,
# inspect the images' symbols, compare their numbers with a host build of the same code, and run the
# aarch64 unit tests under qemu-aarch64-static. A host project of its own (build dir
# build-target-host), pointed at the cross build dirs; tools/scripts/target-tests drives it:
#   cmake -S tests/target/checks -B build-target-host -DMINORCTL_M7_BUILD_DIR=$PWD/build-m7 \
#         -DMINORCTL_M4F_BUILD_DIR=$PWD/build-m4f -DMINORCTL_R5F_BUILD_DIR=$PWD/build-r5f \
#         -DMINORCTL_AARCH64_BUILD_DIR=$PWD/build-aarch64 \
#         -DMINORCTL_M7_SECOND_BUILD_DIR=$PWD/build-m7-release -DMINORCTL_M4F_SECOND_BUILD_DIR=$PWD/build-m4f-release
#   cmake --build build-target-host && ctest --test-dir build-target-host -L target
# Adding a check for a new image: give it a host reference with minorctl_add_host_reference() and
# register run + compare tests in minorctl_add_core_checks(). compare-outputs.sh requires bit
# identity; compare-results.sh (the experiment) takes per-value rules: exact, relative or absolute.
cmake_minimum_required(VERSION 3.20)
project(minorctl_target_checks LANGUAGES CXX)
enable_testing()

get_filename_component(MINORCTL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../../.. ABSOLUTE)
set(MINORCTL_M7_BUILD_DIR "" CACHE PATH "Build dir configured with toolchains/cortex-m7.cmake")
set(MINORCTL_M4F_BUILD_DIR "" CACHE PATH "Build dir configured with toolchains/cortex-m4f.cmake")
set(MINORCTL_R5F_BUILD_DIR "" CACHE PATH "Build dir configured with toolchains/cortex-r5f.cmake")
set(MINORCTL_AARCH64_BUILD_DIR "" CACHE PATH "Build dir configured with toolchains/aarch64-linux-gnu.cmake")
set(MINORCTL_M7_SECOND_BUILD_DIR "" CACHE PATH "A Cortex-M7 build of another build type (only its experiment and Panda images)")
set(MINORCTL_M4F_SECOND_BUILD_DIR "" CACHE PATH "A Cortex-M4F build of another build type (only its experiment and Panda images)")
find_program(MINORCTL_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
set(CHECKS ${CMAKE_CURRENT_SOURCE_DIR})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_subdirectory(${MINORCTL_ROOT}/lib ${CMAKE_BINARY_DIR}/minorctl-lib)  # minorctl::core

# Host reference builds: the same flags that make target and host agree bit for bit
# (docs/decisions/0001): no fused multiply-add, no SIMD reordering in Eigen.
add_library(minorctl_host_reference INTERFACE)
target_compile_options(minorctl_host_reference INTERFACE -ffp-contract=off -Wall -Wextra -Wpedantic -Werror)
target_compile_definitions(minorctl_host_reference INTERFACE EIGEN_DONT_VECTORIZE)
target_include_directories(minorctl_host_reference INTERFACE ${MINORCTL_ROOT}/platform/baremetal/include)
target_link_libraries(minorctl_host_reference INTERFACE minorctl::core)

# minorctl_add_host_reference(<name> SOURCES ...): <name>-double and <name>-float host programs.
function(minorctl_add_host_reference name)
  cmake_parse_arguments(R "" "" "SOURCES" ${ARGN})
  foreach(scalar double float)
    add_executable(${name}-${scalar} ${R_SOURCES} ${CHECKS}/host_board.cpp
      ${MINORCTL_ROOT}/platform/baremetal/src/print.cpp)
    target_compile_definitions(${name}-${scalar} PRIVATE MINORCTL_TARGET_SCALAR=${scalar})
    target_link_libraries(${name}-${scalar} PRIVATE minorctl_host_reference)
  endforeach()
endfunction()

set(FIRMWARE ${MINORCTL_ROOT}/platform/baremetal/firmware)
minorctl_add_host_reference(smoke SOURCES ${FIRMWARE}/smoke_main.cpp)
minorctl_add_host_reference(experiment SOURCES ${FIRMWARE}/experiment_main.cpp ${FIRMWARE}/control_step.cpp)
minorctl_add_host_reference(libm SOURCES ${MINORCTL_ROOT}/platform/baremetal/probes/libm_probe.cpp)

# How the experiment's printed results are compared (compare-results.sh; docs/embedded.md, "Results
# on the target", derives the bounds). Never compared: the stack figures (the host does not paint its
# stack) and the torque digests (they change with any last-bit difference: newlib's sin/cos are not
# bit-identical to glibc's, see the libm probe). Bus and status values are always exact.
set(EXPERIMENT_SKIP "skip:stack|digest")
set(EXPERIMENT_EXACT "exact:completed|status|fault|cycles|samples|can_frames|saturations|overruns|changed|scalar_bytes")
# Same scalar, different libm (last-bit differences of sin/cos): relative bounds far above the ~1e-14
# measured and far below anything the bus can resolve (0.2 N m, 6e-6 rad).
set(EXPERIMENT_SAME_SCALAR_RULES ${EXPERIMENT_SKIP} ${EXPERIMENT_EXACT} "rel:^proposed[.]:1e-9" "rel:.:1e-6")
# float against double (or against float with another libm), proposed law: the values may differ by
# what one encoder increment per joint (6.0e-6 rad) and one per-mille torque step per joint (0.2 N m)
# change them. Baselines: they pass close to singular configurations where any difference grows, so
# float and double runs of them are different trajectories; only their bus and status values are compared.
set(EXPERIMENT_FLOAT_RULES "skip:^scalar_bytes$" ${EXPERIMENT_SKIP} ${EXPERIMENT_EXACT}
  "abs:^proposed[.]peak_tau_norm_Nm:0.35" "abs:^proposed[.]sum_tau_norm_Nm:150"
  "abs:^proposed[.]min_abs_d:3.2e-4" "abs:^proposed[.].*task_err_m:5.4e-5"
  "skip:^(khatib|hollerbach-suh|rdc)[.]")

# What a run of the experiment and of the Panda's instruction-counting image must print, in order.
set(EXPERIMENT_RUN_LINES "^proposed[.]completed = 1$" "^proposed[.]can_frames = [1-9]" "^EXPERIMENT PASSED$")
set(PANDA_STEPCOUNT_RUN_LINES "^stepcount_arm = panda$" "^stepcount_law = proposed$" "^last_status = [0-2]$"
  "^proposed[.]step_stack_peak_bytes = [1-9][0-9]*$" "^stepcount_law = rdc$" "^last_status = [0-2]$" "^STEPCOUNT DONE$")

set(ALLOCATION_SYMBOLS "^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|memalign|_memalign_r|aligned_alloc|_sbrk|_sbrk_r|sbrk|_Znw.*|_Zna.*)$")
set(EXCEPTION_SYMBOLS "^(__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__cxa_rethrow|__gxx_personality_v0|__aeabi_unwind_cpp_pr[0-9]|_Unwind_.*|__gnu_unwind_.*)$")
# libgcc's soft-float double helpers (EABI and GNU names): their presence means double arithmetic.
set(SOFT_DOUBLE_SYMBOLS "^(__aeabi_d[a-z0-9]+|__aeabi_[a-z0-9]*2d|__[a-z]*df[0-9]?|__[a-z]*dfs[id]|__truncdfsf2)$")

# Registers the checks of one bare-metal build dir (Cortex-M7/M4F on QEMU's MPS2, Cortex-R5F on QEMU's
# ZCU102). Runs in a function so that each build's minorctl-target-info.cmake stays in its own scope.
function(minorctl_add_core_checks build_dir)
  if(NOT build_dir)
    return()
  endif()
  if(NOT EXISTS ${build_dir}/minorctl-target-info.cmake)
    message(FATAL_ERROR "${build_dir} is not a configured bare-metal build (no minorctl-target-info.cmake)")
  endif()
  include(${build_dir}/minorctl-target-info.cmake)
  string(TOUPPER ${MINORCTL_TARGET_CORE} core)
  set(smoke ${MINORCTL_IMAGE_minorctl_smoke})
  get_filename_component(image_dir ${smoke} DIRECTORY)  # build-<core>/platform/<board>
  if(MINORCTL_TARGET_BOARD STREQUAL "zynqmp_r5")
    # The R5 starts through the A53 release stub, prints on UART0 and exits over semihosting.
    find_program(MINORCTL_QEMU_SYSTEM_AARCH64 qemu-system-aarch64 REQUIRED)
    set(run ${CHECKS}/run-image.sh ${MINORCTL_ROOT}/tools/scripts/zynqmp-run ${MINORCTL_QEMU_MACHINE})
    # An undefined instruction is the R5's undefined-instruction exception (vector 0x04).
    set(fault_line "^FAULT: undefined instruction")
  else()
    set(run ${CHECKS}/run-image.sh ${MINORCTL_QEMU_SYSTEM_ARM} ${MINORCTL_QEMU_MACHINE})
    set(fault_line "^FAULT: HardFault")  # on the M profile the UsageFault escalates to HardFault
  endif()

  add_test(NAME ${core}.SmokeImageRunsAndPasses COMMAND ${run} ${smoke} 0 "^scalar_bytes = " "^SMOKE PASSED$")
  add_test(NAME ${core}.SmokeMatchesHostBitForBit
    COMMAND ${CHECKS}/compare-outputs.sh ${CMAKE_BINARY_DIR}/smoke-${MINORCTL_TARGET_SCALAR}.out
            ${image_dir}/minorctl-smoke-${MINORCTL_TARGET_CORE}.${MINORCTL_QEMU_MACHINE}.out)
  set_tests_properties(${core}.SmokeMatchesHostBitForBit PROPERTIES
    DEPENDS "${core}.SmokeImageRunsAndPasses;Host.SmokeReference${MINORCTL_TARGET_SCALAR}")
  # The experiment image: the paper's experiment in closed loop over CiA 402 frames.
  set(experiment ${MINORCTL_IMAGE_minorctl_experiment})
  set(experiment_out ${image_dir}/minorctl-experiment-${MINORCTL_TARGET_CORE}.${MINORCTL_QEMU_MACHINE}.out)
  add_test(NAME ${core}.ExperimentImageRunsTheClosedLoop
    COMMAND ${run} ${experiment} 0 ${EXPERIMENT_RUN_LINES})
  set(compare ${CHECKS}/compare-results.sh)
  if(MINORCTL_TARGET_SCALAR STREQUAL "double")
    # Same scalar, different libm: not bit-identical (the torque digests differ) on any core. On the R5
    # the results also differ from the M7's in the last bits: the M7's newlib libm (multilib
    # thumb/v7e-m+dp) uses fused multiply-add inside sin/cos, the R5's (thumb/v7+fp, VFPv3 has no FMA)
    # cannot (docs/embedded.md, "Cortex-R5F"); the same-scalar rules hold for both.
    add_test(NAME ${core}.ExperimentMatchesHostDouble
      COMMAND ${compare} ${CMAKE_BINARY_DIR}/experiment-double.out ${experiment_out} ${EXPERIMENT_SAME_SCALAR_RULES})
    set_tests_properties(${core}.ExperimentMatchesHostDouble PROPERTIES
      DEPENDS "${core}.ExperimentImageRunsTheClosedLoop;Host.ExperimentReferencedouble")
  else()
    add_test(NAME ${core}.ExperimentWithinFloatBoundOfHostFloat
      COMMAND ${compare} ${CMAKE_BINARY_DIR}/experiment-float.out ${experiment_out} ${EXPERIMENT_FLOAT_RULES})
    add_test(NAME ${core}.ExperimentWithinFloatBoundOfDouble
      COMMAND ${compare} ${CMAKE_BINARY_DIR}/experiment-double.out ${experiment_out} ${EXPERIMENT_FLOAT_RULES})
    set_tests_properties(${core}.ExperimentWithinFloatBoundOfHostFloat PROPERTIES
      DEPENDS "${core}.ExperimentImageRunsTheClosedLoop;Host.ExperimentReferencefloat")
    set_tests_properties(${core}.ExperimentWithinFloatBoundOfDouble PROPERTIES
      DEPENDS "${core}.ExperimentImageRunsTheClosedLoop;Host.ExperimentReferencedouble")
  endif()

  if(NOT MINORCTL_TARGET_NDEBUG)
    add_test(NAME ${core}.AssertCommandsZeroTorqueThenExits
      COMMAND ${run} ${MINORCTL_IMAGE_minorctl_probe_assert} 2 "^zero torque commanded$" "^ASSERT FAILED: ")
  endif()
  add_test(NAME ${core}.FaultCommandsZeroTorqueThenExits
    COMMAND ${run} ${MINORCTL_IMAGE_minorctl_probe_fault} 3 "^zero torque commanded$" "${fault_line}")

  foreach(probe new malloc printf)
    add_test(NAME ${core}.HeapGuardRejects_${probe}
      COMMAND ${CHECKS}/expect-link-failure.sh ${CMAKE_COMMAND} ${build_dir} minorctl-probe-alloc-${probe}
              "minorctl heap guard")
    # one build at a time per build dir
    set_tests_properties(${core}.HeapGuardRejects_${probe} PROPERTIES RESOURCE_LOCK ${build_dir})
  endforeach()

  # The instruction-counting images (tools/scripts/embedded-costs counts them; here they only have to run):
  # every law's counted steps end without a fault, and the Panda image reports the stack of its steps.
  # Only where the build's `all` makes them (minorctl-target-info.cmake lists them).
  set(images ${smoke} ${MINORCTL_IMAGE_minorctl_probe_fault} ${experiment})
  if(DEFINED MINORCTL_IMAGE_minorctl_stepcount)
    add_test(NAME ${core}.StepcountImageRuns
      COMMAND ${run} ${MINORCTL_IMAGE_minorctl_stepcount} 0 "^stepcount_arm = 3r$" "^stepcount_law = proposed$"
              "^last_status = [0-2]$" "^stepcount_law = rdc$" "^last_status = [0-2]$" "^STEPCOUNT DONE$")
    list(APPEND images ${MINORCTL_IMAGE_minorctl_stepcount})
  endif()
  if(DEFINED MINORCTL_IMAGE_minorctl_stepcount_panda)
    add_test(NAME ${core}.PandaStepcountImageRuns
      COMMAND ${run} ${MINORCTL_IMAGE_minorctl_stepcount_panda} 0 ${PANDA_STEPCOUNT_RUN_LINES})
    list(APPEND images ${MINORCTL_IMAGE_minorctl_stepcount_panda})
  endif()
  if(DEFINED MINORCTL_IMAGE_minorctl_can_master)  # the R5's CAN master (platform/zynqmp/firmware)
    list(APPEND images ${MINORCTL_IMAGE_minorctl_can_master})
  endif()
  add_test(NAME ${core}.ImagesLinkNoAllocator
    COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "allocation symbols" "${ALLOCATION_SYMBOLS}" ${images})
  add_test(NAME ${core}.ImagesLinkNoExceptionHandling
    COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "exception-handling symbols" "${EXCEPTION_SYMBOLS}" ${images})
  if(MINORCTL_TARGET_SCALAR STREQUAL "float")
    add_test(NAME ${core}.ImagesLinkNoSoftDouble
      COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "soft-float double helpers" "${SOFT_DOUBLE_SYMBOLS}" ${images})
  endif()
endfunction()

# The images with the laws in them (the 3R experiment, the Panda's step) from a Cortex-M build of a
# second build type (tools/scripts/target-tests: CMake's Release, -O3), beside the default build:
# "no heap" must hold at every optimisation level (docs/embedded.md). Their link is the heap guard
# (heap_guard.ld); here no allocator, exception-handling or (M4F) soft-double symbol, both run under
# QEMU, and both print what the default build's images print, every value to the bit
# (-ffp-contract=off, no -ffast-math: the same IEEE operations at every level), apart from the stack
# figures, which the code generation changes.
function(minorctl_add_build_type_checks build_dir default_build_dir)
  if(NOT build_dir)
    return()
  endif()
  if(NOT EXISTS ${build_dir}/minorctl-target-info.cmake OR NOT EXISTS ${default_build_dir}/minorctl-target-info.cmake)
    message(FATAL_ERROR "${build_dir} and ${default_build_dir} must be configured bare-metal builds")
  endif()
  include(${default_build_dir}/minorctl-target-info.cmake)
  set(default_experiment ${MINORCTL_IMAGE_minorctl_experiment})
  set(default_panda ${MINORCTL_IMAGE_minorctl_stepcount_panda})
  include(${build_dir}/minorctl-target-info.cmake)
  load_cache(${build_dir} READ_WITH_PREFIX second_ CMAKE_BUILD_TYPE)
  string(TOUPPER ${MINORCTL_TARGET_CORE} core)
  set(name ${core}.${second_CMAKE_BUILD_TYPE})
  set(run ${CHECKS}/run-image.sh ${MINORCTL_QEMU_SYSTEM_ARM} ${MINORCTL_QEMU_MACHINE})
  set(experiment ${MINORCTL_IMAGE_minorctl_experiment})
  set(panda ${MINORCTL_IMAGE_minorctl_stepcount_panda})
  add_test(NAME ${name}.ImagesLinkNoAllocator
    COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "allocation symbols" "${ALLOCATION_SYMBOLS}"
            ${experiment} ${panda})
  add_test(NAME ${name}.ImagesLinkNoExceptionHandling
    COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "exception-handling symbols" "${EXCEPTION_SYMBOLS}"
            ${experiment} ${panda})
  if(MINORCTL_TARGET_SCALAR STREQUAL "float")
    add_test(NAME ${name}.ImagesLinkNoSoftDouble
      COMMAND ${CHECKS}/check-symbols.sh ${MINORCTL_TARGET_NM} "soft-float double helpers" "${SOFT_DOUBLE_SYMBOLS}"
              ${experiment} ${panda})
  endif()
  add_test(NAME ${name}.ExperimentImageRunsTheClosedLoop COMMAND ${run} ${experiment} 0 ${EXPERIMENT_RUN_LINES})
  add_test(NAME ${name}.PandaStepcountImageRuns COMMAND ${run} ${panda} 0 ${PANDA_STEPCOUNT_RUN_LINES})
  # Every line of the output but the stack figures (names containing "stack") is the same.
  set(same_output bash -c "diff <(grep -v stack \"$1\") <(grep -v stack \"$2\") && echo \"checked: $2 prints what $1 does\"" bash)
  foreach(image experiment panda)
    string(REGEX REPLACE "[.]elf$" ".${MINORCTL_QEMU_MACHINE}.out" out ${${image}})
    string(REGEX REPLACE "[.]elf$" ".${MINORCTL_QEMU_MACHINE}.out" default_out ${default_${image}})
    set(test ${name}.ExperimentSameAsDefaultBuild)
    set(runs "${core}.ExperimentImageRunsTheClosedLoop;${name}.ExperimentImageRunsTheClosedLoop")
    if(image STREQUAL "panda")
      set(test ${name}.PandaStepcountSameAsDefaultBuild)
      set(runs "${core}.PandaStepcountImageRuns;${name}.PandaStepcountImageRuns")
    endif()
    add_test(NAME ${test} COMMAND ${same_output} ${default_out} ${out})
    set_tests_properties(${test} PROPERTIES DEPENDS "${runs}")
  endforeach()
endfunction()

foreach(scalar double float)
  add_test(NAME Host.SmokeReference${scalar}
    COMMAND sh -c "\"$1\" > \"$2\"" sh $<TARGET_FILE:smoke-${scalar}> ${CMAKE_BINARY_DIR}/smoke-${scalar}.out)
  add_test(NAME Host.ExperimentReference${scalar}
    COMMAND sh -c "\"$1\" > \"$2\"" sh $<TARGET_FILE:experiment-${scalar}> ${CMAKE_BINARY_DIR}/experiment-${scalar}.out)
endforeach()
minorctl_add_core_checks("${MINORCTL_M7_BUILD_DIR}")
minorctl_add_core_checks("${MINORCTL_M4F_BUILD_DIR}")
minorctl_add_core_checks("${MINORCTL_R5F_BUILD_DIR}")
minorctl_add_build_type_checks("${MINORCTL_M7_SECOND_BUILD_DIR}" "${MINORCTL_M7_BUILD_DIR}")
minorctl_add_build_type_checks("${MINORCTL_M4F_SECOND_BUILD_DIR}" "${MINORCTL_M4F_BUILD_DIR}")

if(MINORCTL_AARCH64_BUILD_DIR)
  add_test(NAME Aarch64.UnitTestsPassUnderQemu
    COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${MINORCTL_AARCH64_BUILD_DIR} -L unit --output-on-failure)
endif()

get_property(all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${all_tests} PROPERTIES LABELS target)
