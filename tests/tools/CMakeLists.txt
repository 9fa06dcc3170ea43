# Command-line behaviour of the host programs and the consistency of the docs with them.
if(TARGET minorctl-sim)
  add_test(NAME ResultsDocMatchesSimulator
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/make-results.py --sim $<TARGET_FILE:minorctl-sim> --check)
  set_tests_properties(ResultsDocMatchesSimulator PROPERTIES LABELS sim)
  # The study of docs/results.md ("Beyond the paper's line"), one test per arm so they run in parallel.
  # Label `study`, not `sim`: together about 4 minutes, so the test suite (tools/scripts/run-tests, CI)
  # leaves them out and `ctest -L study` (or make-study.py --check) runs them. SimCliContract checks the
  # study's mode itself (determinism across --jobs, row counts, ranges, bad values) in CI.
  foreach(arm planar3 panda iiwa14)
    add_test(NAME StudyDocMatchesSimulator_${arm}
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/make-study.py --sim $<TARGET_FILE:minorctl-sim> --arm ${arm} --check)
    set_tests_properties(StudyDocMatchesSimulator_${arm} PROPERTIES LABELS study)
  endforeach()
  # docs/results.md, "A plant that is not the controller": both engines, so only where MuJoCo is built.
  if(MINORCTL_HAVE_MUJOCO)
    add_test(NAME RobustnessDocMatchesSimulator
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/make-robustness.py --sim $<TARGET_FILE:minorctl-sim> --check --jobs 1)
    set_tests_properties(RobustnessDocMatchesSimulator PROPERTIES LABELS sim)
  endif()
  add_test(NAME SimCliContract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh $<TARGET_FILE:minorctl-sim>)
  set_tests_properties(SimCliContract PROPERTIES LABELS sim)
endif()
# The host programs' shared code (tools/common): the fixed-memory cycle statistics.
minorctl_add_test(tools_cycle_timing_test LABEL unit SOURCES cycle_timing_test.cpp)
target_link_libraries(tools_cycle_timing_test PRIVATE minorctl_tools_common)
add_test(NAME CoreUsableFromAnotherProject COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(CoreUsableFromAnotherProject PROPERTIES LABELS unit)
# minorctl-model: the URDF route (generated headers equal the shipped models, --eval, bad input).
if(TARGET minorctl-model)
  add_subdirectory(model)
endif()
# minorctl-decode: the candump line parser and the text of golden frames of each protocol
# (tools/common: candump_line.hpp, frame_text.hpp), and the program's command-line contract.
minorctl_add_test(tools_decode_test LABEL unit SOURCES decode_test.cpp)
target_link_libraries(tools_decode_test PRIVATE minorctl_tools_common)
# The program's contract on the host only: the script runs the binary itself, not through the
# cross-compiling emulator (the aarch64 tier runs tools_decode_test there).
if(TARGET minorctl-decode AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME DecodeCliContract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/decode_cli_test.sh $<TARGET_FILE:minorctl-decode>)
  set_tests_properties(DecodeCliContract PROPERTIES LABELS unit)
endif()
# The drive flags minorctl-ctrl and minorctl-plant share (interfaces, buses, nodes), and the per-bus traffic of the summary.
minorctl_add_test(tools_drive_flags_test LABEL unit SOURCES drive_flags_test.cpp)
target_link_libraries(tools_drive_flags_test PRIVATE minorctl_tools_common)
minorctl_add_test(tools_bus_traffic_test LABEL unit SOURCES bus_traffic_test.cpp)
target_link_libraries(tools_bus_traffic_test PRIVATE minorctl_tools_common)
# Each 7-joint law's step compiled once in the host build (minorctl::arms), and the check that says
# so able to fail (docs/testing.md, "CI's time").
if(TARGET minorctl_arms_serial7 AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME SevenJointLawsCompiledOnce COMMAND bash ${PROJECT_SOURCE_DIR}/tools/scripts/check-instantiations ${PROJECT_BINARY_DIR})
  add_test(NAME InstantiationCheckFindsASecondCopy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_instantiations_test.sh
    ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} $<TARGET_OBJECTS:minorctl_arms_serial7>)
  set_tests_properties(SevenJointLawsCompiledOnce InstantiationCheckFindsASecondCopy PROPERTIES LABELS unit)
endif()
# The scripts that plot and tabulate runs (plot.py, plot_spatial.py, run-hil's hil-table.py,
# make-results.py, make-study.py, hil_test.py's CSV reading) fed empty and truncated CSVs: each names
# the run and why, draws what it can, never a traceback (tools/scripts/run_data.py).
add_test(NAME ScriptsNamePartialRuns COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/partial_runs_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(ScriptsNamePartialRuns PROPERTIES LABELS unit)
