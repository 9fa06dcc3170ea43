# Tests of the control core (lib/include/minorctl/core). Few binaries on purpose: each one links
# GoogleTest and instantiates Eigen-heavy templates for double and float.
# (Every test binary is built at -O1 with line tables: tests/CMakeLists.txt, minorctl_add_test.)
# The core's tests: the shared arm types from minorctl::arms (minorctl/arms/compiled_arms.hpp),
# the others (planar arms of 4 and 7 joints, float) instantiated in the test itself.
function(minorctl_core_test name)
  minorctl_add_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE minorctl::arms)
endfunction()

# Kinematics and dynamics of PlanarArm, RK4.
minorctl_core_test(core_planar_arm_test LABEL unit SOURCES
  planar_arm_kinematics_test.cpp
  planar_arm_dynamics_test.cpp)

# Minors, minor measure and gradient, subsets, pseudoinverses and null space.
minorctl_core_test(core_minors_test LABEL unit SOURCES
  minors_test.cpp
  pseudoinverse_test.cpp)

# The core's heap-free eigenvalue solver, bit for bit Eigen's SelfAdjointEigenSolver.
minorctl_core_test(core_symmetric_eigen_test LABEL unit SOURCES symmetric_eigen_test.cpp)

# The limit stage: its QP against an exhaustive active-set search, its task scale against an LP.
minorctl_add_test(core_limits_test LABEL unit SOURCES limit_stage_test.cpp)
# The stage inside the four laws, in closed loop on the paper's arm.
minorctl_core_test(core_limits_law_test LABEL unit SOURCES limits_in_the_law_test.cpp)

# The portable random generator of the samplings (no Eigen: a small binary).
minorctl_add_test(core_splitmix64_test LABEL unit SOURCES splitmix64_test.cpp)

# The four laws against their equations, safety in the step.
minorctl_core_test(core_laws_test LABEL unit SOURCES laws_test.cpp)

# The task's trajectories: the paper's line, forth and back.
minorctl_core_test(core_trajectory_test LABEL unit SOURCES trajectory_test.cpp)

# No heap in the step: its own binary, because it replaces the global operator new.
minorctl_core_test(core_no_allocation_test LABEL unit SOURCES no_allocation_test.cpp)

# The paper's experiment (Sec. 4) in closed loop.
minorctl_core_test(core_paper_experiment_test LABEL sim SOURCES paper_experiment_test.cpp)

# ---- The spatial core (SerialArm, models, adjugate, structural zeros, rotations): issue 9, sec. 5 ----
# Kinematics and dynamics of SerialArm against independent references, the adjugate, the
# structural zeros of the shipped arms, rotation vectors and the constexpr trigonometry.
minorctl_core_test(core_spatial_test LABEL unit SOURCES
  serial_arm_test.cpp
  adjugate_test.cpp
  structural_zeros_test.cpp
  rotation_test.cpp)

# The four laws in closed loop on the Panda's pose task (a smoke test of the spatial core in use).
minorctl_core_test(core_serial_arm_closed_loop_test LABEL sim SOURCES serial_arm_closed_loop_test.cpp)

# No heap in the spatial step (10^6 proposed steps on the Panda, 9 s; label sim, so the emulated
# aarch64 tier leaves it out): its own binary, because it
# replaces the global operator new (allocation_probe.hpp).
minorctl_core_test(core_serial_arm_no_allocation_test LABEL sim SOURCES serial_arm_no_allocation_test.cpp)

# SerialArm against KDL (liborocos-kdl-dev, installed by tools/scripts/deps.sh), with the KDL chain
# of tools/common (minorctl/tools/kdl_chain.hpp, which the benchmark's KDL peer shares). Without KDL
# the check does not vanish: a test that fails with the reason takes its place.
# Cross builds (aarch64) leave it out: KDL is a host library there, and the host tier runs it.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  find_library(MINORCTL_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl)
  find_path(MINORCTL_KDL_INCLUDE_DIR kdl/chaindynparam.hpp HINTS ${orocos_kdl_INCLUDE_DIRS})
endif()
if(MINORCTL_KDL_LIBRARY AND MINORCTL_KDL_INCLUDE_DIR)
  minorctl_core_test(core_serial_arm_kdl_test LABEL unit SOURCES serial_arm_kdl_test.cpp
    LIBS ${MINORCTL_KDL_LIBRARY} minorctl_test_support)
  target_include_directories(core_serial_arm_kdl_test SYSTEM PRIVATE ${MINORCTL_KDL_INCLUDE_DIR})
  target_include_directories(core_serial_arm_kdl_test PRIVATE ${PROJECT_SOURCE_DIR}/tools/common/include)
else()
  message(WARNING "KDL (liborocos-kdl-dev) not found: core_serial_arm_kdl_test is replaced by a failing test; "
                  "install it with tools/scripts/deps.sh")
  add_test(NAME SerialArmKdl.KdlIsInstalled
    COMMAND sh -c "echo 'KDL (liborocos-kdl-dev) was not found when this tree was configured: install it (tools/scripts/deps.sh) and re-run cmake' >&2; exit 1")
  set_tests_properties(SerialArmKdl.KdlIsInstalled PROPERTIES LABELS unit)
endif()
