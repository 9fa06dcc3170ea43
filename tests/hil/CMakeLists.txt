# Hardware-in-the-loop tests (label hil): minorctl-ctrl against minorctl-plant in closed loop over
# a vcan interface. Built with ASan (run-tests sanitize) they run only on a kernel with vcan: ASan's
# shadow memory does not fit a user-mode Linux process's address space, so there every instrumented
# program aborts at start. Run them through tools/scripts/hil-tests (inside tools/scripts/with-vcan); with
# no vcan or no AF_CAN they report SKIPPED with the reason (exit 77). docs/hil.md explains them.
if(NOT (TARGET minorctl-plant AND TARGET minorctl-ctrl AND TARGET minorctl-sim AND TARGET minorctl-impair))
  return()
endif()

# The effect of the frames' quantisation on the closed loop, measured on the simulator.
find_package(CLI11 REQUIRED)
add_executable(hil-quantisation-bound quantisation_bound.cpp)
target_link_libraries(hil-quantisation-bound PRIVATE minorctl::core minorctl::arms minorctl_tools_common minorctl_urdf_arm minorctl_policy CLI11::CLI11)
# -O1 and line tables, as minorctl-sim: three arm types' laws at -O2 triple the compile time, and
# -O1 computes the same IEEE arithmetic (the Panda's 819-run ensemble takes seconds either way).
target_compile_options(hil-quantisation-bound PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1 -O1>)

set(hil_driver /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hil_test.py
  --plant $<TARGET_FILE:minorctl-plant> --ctrl $<TARGET_FILE:minorctl-ctrl> --sim $<TARGET_FILE:minorctl-sim>
  --bound $<TARGET_FILE:hil-quantisation-bound> --impair $<TARGET_FILE:minorctl-impair> --work ${CMAKE_CURRENT_BINARY_DIR}/work)

# hil_case(<test name> <case> [args...]): one case of hil_test.py as a CTest test.
function(hil_case name case)
  add_test(NAME ${name} COMMAND ${hil_driver} ${case} ${ARGN})
  # Every case uses the same bus (vcan3 when hil-tests made it, else MINORCTL_TEST_IFACE): serial.
  set_tests_properties(${name} PROPERTIES LABELS hil SKIP_RETURN_CODE 77 RESOURCE_LOCK minorctl_hil_bus TIMEOUT 300)
endfunction()

foreach(method proposed khatib hollerbach-suh rdc)
  hil_case(HilLockstepMatchesSimulator_${method} lockstep ${method})
endforeach()
hil_case(HilRealTime500HzCompletesTrajectory realtime 500)
hil_case(HilRealTime1kHzCompletesTrajectory realtime 1000)
hil_case(HilPlantKilledControllerSafeStops plant-killed)
hil_case(HilControllerKilledDrivesFault ctrl-killed)
hil_case(HilMalformedFramesAreCountedAndIgnored malformed)
hil_case(HilErrorPassiveFrameSafeStops error-frame passive)
hil_case(HilBusOffFrameSafeStops error-frame bus-off)
hil_case(HilWrongInterfaceNameIsReported bad-iface)
hil_case(HilNodeThatNeverBootsIsReported never-boots)
hil_case(HilCandumpDecodesInTsharkCanopen tshark)
hil_case(HilStalledControllerDoesNotSendAStaleTorque stall)
# A lossy, late bus (minorctl-impair between the controller on vcan4 and the plant on vcan3), 10 %
# of each kind in lockstep. tools/scripts/impairment-table runs every kind and rate, both modes.
foreach(kind drop duplicate reorder corrupt delay)
  hil_case(HilImpairedBus_${kind}_10pct_TracksOrSafeStops impaired ${kind}=0.1)
endforeach()
# Node 2's feedback (TPDO1, 0x182) lost for good: the stop names it within 3 cycles of the tolerance.
hil_case(HilSilencedFeedbackIsActedOnWithinItsTolerance impaired silence=0x182,tolerance=2)
set_tests_properties(HilRealTime500HzCompletesTrajectory HilRealTime1kHzCompletesTrajectory
  HilStalledControllerDoesNotSendAStaleTorque PROPERTIES RUN_SERIAL TRUE)
hil_case(HilSupervisionStopsALawThatLeavesThePath supervision)
hil_case(HilDuplicateNodeIdsAreNotASuccess duplicate-node)
# ODrive CAN Simple and MIT-mode drives: the same program pair with --protocol.
foreach(proto odrive mit)
  hil_case(HilProtocol_${proto}_LockstepMatchesSimulator protocol ${proto}:lockstep)
  hil_case(HilProtocol_${proto}_PlantKilledControllerSafeStops protocol ${proto}:plant-killed)
  hil_case(HilProtocol_${proto}_ControllerKilledDrivesOwnWatchdog protocol ${proto}:ctrl-killed)
  hil_case(HilProtocol_${proto}_JointThatNeverAnswersIsReported protocol ${proto}:never-answers)
  hil_case(HilProtocol_${proto}_MalformedFramesAreCountedAndIgnored protocol ${proto}:malformed)
endforeach()
# The drives' first replies 30 ms late, past the controller's first retry: the lockstep run is the
# one without the delay, for every protocol (docs/protocol.md, "Which cycle a reply answers").
# Held past the answer timeouts (0.3 s): the controller stops at bring-up naming the node.
foreach(proto cia402 odrive mit)
  hil_case(HilLateFirstReply_${proto}_RunEqualsTheUndelayedOne late-first-reply ${proto})
  hil_case(HilLateFirstReply_${proto}_PastTheTimeoutStopsNamingTheNode late-first-reply ${proto}:0.3)
endforeach()
# ODrive axes send heartbeats unasked: one before the hold (every 2 ms here, the hold from the
# controller's 7th frame, its first after every axis's heartbeat came) ends the bring-up, and the
# 0.3 s silence after it is a heartbeat lost, exit 3, before any cycle of the law.
hil_case(HilLateFirstReply_odrive_HeartbeatBeforeTheHoldThenSilenceStopsTheRun late-first-reply odrive:0.3:0.002)
# Two buses (vcan3 and vcan5): joints 1-2 on one, joint 3 on the other, for every protocol.
foreach(proto cia402 odrive mit)
  hil_case(HilTwoBuses_${proto}_LockstepEqualsOneBus twobus ${proto}:lockstep)
endforeach()
hil_case(HilTwoBuses_cia402_PlantKilledSafeStopsBothBuses twobus cia402:plant-killed)
hil_case(HilTwoBuses_mit_PlantKilledSafeStopsBothBuses twobus mit:plant-killed)
hil_case(HilProtocol_mit_ClampedTorqueIsABoundCrossed protocol mit:clamped)
# The Panda over CAN (issue 10's examples): CiA 402 on two buses at 500 Hz, MIT on four at 1 kHz.
if(MINORCTL_CTRL_SPATIAL)
  hil_case(HilSpatial_panda_cia402_2Buses500Hz_MatchesSimulator spatial panda:cia402:2:500)
  hil_case(HilSpatial_panda_mit_4Buses1kHz_MatchesSimulator spatial panda:mit:4:1000)
  # A task that leaves joint 6's range without the limit stage: with it, exit 0 and every bound
  # held; with --limits off the supervisor stops it (exit 3) on the joint position.
  hil_case(HilSpatial_panda_cia402_LimitsKeepTheRangeTheTaskLeaves spatial-limits panda:cia402:2:500)
  # A 7-joint arm this project does not ship (tests/urdf/arm7.urdf), run by every program with
  # --urdf --base --tip --q0 --accel, no code written: the spatial case's checks, on the own engine
  # and with MuJoCo loading the same URDF in the plant.
  if(TARGET minorctl_urdf)
    hil_case(HilUrdfArm_arm7_cia402_500Hz_MatchesSimulator spatial arm7:cia402:1:500)
    if(MINORCTL_HAVE_MUJOCO)
      hil_case(HilUrdfArm_arm7_cia402_MujocoPlantMatchesSimulator spatial-mujoco-nominal arm7:cia402:1:500)
    endif()
  endif()
  # The plant's arm in MuJoCo: matches the simulator with the nominal model; with an unmodelled
  # 1 kg payload the run tracks within the bounds, or stops on the (tightened) task-error bound.
  if(MINORCTL_HAVE_MUJOCO)
    hil_case(HilSpatial_panda_cia402_MujocoPlantWithAnUnmodelledPayload spatial-mujoco panda:cia402:2:500)
    # docs/results.md, "the proposed law over CAN against MuJoCo's arm": the doc is what the runs print.
    add_test(NAME RobustnessHilDocMatchesController
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/make-robustness.py
        --sim $<TARGET_FILE:minorctl-sim> --hil ${CMAKE_BINARY_DIR} --hil-only --check)
    set_tests_properties(RobustnessHilDocMatchesController PROPERTIES LABELS hil SKIP_RETURN_CODE 77
      RESOURCE_LOCK minorctl_hil_bus TIMEOUT 300)
  endif()
endif()
# The firmware as the CAN master (tools/scripts/firmware-hil runs these): the Cortex-R5F image of a
# build with toolchains/cortex-r5f.cmake under QEMU's ZCU102, its CAN0 bridged to the bus, against
# minorctl-plant. Registered only when that build is named (labels hil and target).
set(MINORCTL_R5F_BUILD_DIR "" CACHE PATH "A build of toolchains/cortex-r5f.cmake: adds the firmware HIL tests")
if(MINORCTL_R5F_BUILD_DIR)
  set(_image ${MINORCTL_R5F_BUILD_DIR}/platform/zynqmp/minorctl-can-master-r5f.elf)
  foreach(what lockstep plant-killed no-drives)
    set(_name HilFirmware_CanMaster_lockstep_MatchesCtrl)
    if(what STREQUAL plant-killed)
      set(_name HilFirmware_CanMaster_PlantKilledSafeStops)
    elseif(what STREQUAL no-drives)
      set(_name HilFirmware_CanMaster_NoDrivesIsNotStarted)
    endif()
    add_test(NAME ${_name} COMMAND ${hil_driver} --firmware ${_image} firmware ${what})
    set_tests_properties(${_name} PROPERTIES LABELS "hil;target" SKIP_RETURN_CODE 77 RESOURCE_LOCK minorctl_hil_bus
      TIMEOUT 1500)
  endforeach()
endif()
