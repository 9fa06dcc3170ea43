# Tests of the control core (lib/include/minorctl/core). Few binaries on purpose: each one links
# GoogleTest and instantiates Eigen-heavy templates for double and float.
#
# Line tables only (-g1) for these binaries: full debug info of the typed Eigen tests makes
# objects of ~200 MB and multiplies the compile time on the shared build machines, while line
# tables keep usable backtraces. A failing test is debugged by rebuilding with -g locally.
function(minorctl_core_test name)
  minorctl_add_test(${name} ${ARGN})
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-g1>)
endfunction()

# Kinematics and dynamics of PlanarArm, RK4.
minorctl_core_test(core_planar_arm_test LABEL unit SOURCES
  planar_arm_kinematics_test.cpp
  planar_arm_dynamics_test.cpp)

# Minors, minor measure and gradient, subsets, pseudoinverses and null space.
minorctl_core_test(core_minors_test LABEL unit SOURCES
  minors_test.cpp
  pseudoinverse_test.cpp)

# The four laws against their equations, safety in the step, the trajectory.
minorctl_core_test(core_laws_test LABEL unit SOURCES laws_test.cpp)

# No heap in the step: its own binary, because it replaces the global operator new.
minorctl_core_test(core_no_allocation_test LABEL unit SOURCES no_allocation_test.cpp)

# The paper's experiment (Sec. 4) in closed loop.
minorctl_core_test(core_paper_experiment_test LABEL sim SOURCES paper_experiment_test.cpp)
