# Each header of lib/include/minorctl/supervision has its test binary.
minorctl_add_test(supervision_supervisor_test LABEL unit SOURCES supervisor_test.cpp)
minorctl_add_test(supervision_overrun_monitor_test LABEL unit SOURCES overrun_monitor_test.cpp)
minorctl_add_test(supervision_supervision_bounds_test LABEL unit SOURCES supervision_bounds_test.cpp)
