# Generic CAN helpers (lib/include/minorctl/can): one test binary per header.
minorctl_add_test(can_impairment_test LABEL unit SOURCES impairment_test.cpp)
minorctl_add_test(can_loopback_test LABEL unit SOURCES loopback_test.cpp)
minorctl_add_test(can_ring_buffer_test LABEL unit SOURCES ring_buffer_test.cpp)
minorctl_add_test(can_bit_field_test LABEL unit SOURCES bit_field_test.cpp)
minorctl_add_test(can_frame_bits_test LABEL unit SOURCES frame_bits_test.cpp)
