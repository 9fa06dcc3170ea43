# Tests of the control core (lib/include/minorctl/core). Few binaries on purpose: each one links
# GoogleTest and instantiates Eigen-heavy templates for double and float.

# Kinematics and dynamics of PlanarArm, RK4.
minorctl_add_test(core_planar_arm_test LABEL unit SOURCES
  planar_arm_kinematics_test.cpp
  planar_arm_dynamics_test.cpp)
