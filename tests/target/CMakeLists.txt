# Host unit tests of the portable pieces the firmware images use (included by tests/CMakeLists.txt).
# The checks that run the images themselves are a separate project: tests/target/checks.
minorctl_add_test(board_text_buffer_test LABEL unit SOURCES board_text_buffer_test.cpp)
target_include_directories(board_text_buffer_test PRIVATE ${PROJECT_SOURCE_DIR}/platform/baremetal/include)
minorctl_add_test(board_can_test LABEL unit SOURCES board_can_test.cpp)
target_include_directories(board_can_test PRIVATE ${PROJECT_SOURCE_DIR}/platform/baremetal/include)
