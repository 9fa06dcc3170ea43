# The ZynqMP CAN driver (platform/zynqmp/include/minorctl/zynqmp) against a register model of the
# controller (fake_can_registers.hpp): header-only, so the host test needs only the include path.
minorctl_add_test(zynqmp_can_controller_test LABEL unit SOURCES can_controller_test.cpp
  LIBS minorctl_test_support)
target_include_directories(zynqmp_can_controller_test PRIVATE ${PROJECT_SOURCE_DIR}/platform/zynqmp/include)
