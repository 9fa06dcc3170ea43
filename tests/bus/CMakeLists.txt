# The protocol-neutral seam (lib/include/minorctl/bus): one test binary per header.
minorctl_add_test(bus_controller_sequence_test LABEL unit SOURCES controller_sequence_test.cpp)
minorctl_add_test(bus_controller_loop_test LABEL unit SOURCES controller_loop_test.cpp)
minorctl_add_test(bus_joint_map_test LABEL unit SOURCES joint_map_test.cpp)
minorctl_add_test(bus_bus_group_test LABEL unit SOURCES bus_group_test.cpp)
minorctl_add_test(bus_reply_match_test LABEL unit SOURCES reply_match_test.cpp)
minorctl_add_test(bus_fault_latch_test LABEL unit SOURCES fault_latch_test.cpp)
minorctl_add_test(bus_cycle_torque_test LABEL unit SOURCES cycle_torque_test.cpp LIBS minorctl::arms)
