minorctl_add_test(bus_tests LABEL unit SOURCES drive_bus_test.cpp simulated_drive_test.cpp)
