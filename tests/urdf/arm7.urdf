<?xml version="1.0"?>
<!-- A 7-joint arm this project does not ship, as robot descriptions in the field write them: the
     layout of a 7-joint arm with alternating axes (continuous joints 1, 3, 5, 7 without position
     limits; revolute joints 2, 4, 6), with invented masses and inertias. What it exercises in
     minorctl's run-time URDF route (--urdf, tools/urdf/read_arm.hpp): a base welded to a world
     link, fixed joints in the middle of the chain (one with a mass, one rotated and massless), a
     tool frame two fixed joints past the last moving joint (the first with a mass), inertial
     frames rotated against their links, package:// meshes (visual and collision, ignored), and a
     massless branch off the path (a camera, ignored). The tests feed it to minorctl-sim (both
     engines), minorctl-plant and minorctl-ctrl over vcan, and compare it with KDL read by
     kdl_parser (tests/urdf). Chain: world -> tool_frame. -->
<robot name="minorctl_test_arm7">
  <material name="grey"><color rgba="0.75 0.75 0.75 1"/></material>
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0.05 -0.02 0.1" rpy="0 0 0.3"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.000648 -0.000166 0.084487" rpy="0 0 0"/>
      <mass value="1.697"/>
      <inertia ixx="0.004622" ixy="0.000009" ixz="0.00006" iyy="0.004495" iyz="0.000009" izz="0.002079"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/base_link.STL"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/base_link.STL"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15643" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.39"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="-0.000023 -0.010364 -0.07336" rpy="0.3 -0.2 0.5"/>
      <mass value="1.3773"/>
      <inertia ixx="0.00457" ixy="0.000001" ixz="0.000002" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/shoulder_link.STL"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/shoulder_link.STL"/></geometry>
    </collision>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="half_arm_1_link"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.41" upper="2.41" effort="39" velocity="1.39"/>
  </joint>
  <link name="half_arm_1_link">
    <inertial>
      <origin xyz="-0.000044 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.1636"/>
      <inertia ixx="0.011088" ixy="0.000005" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/half_arm_1_link.STL"/></geometry>
    </visual>
  </link>
  <joint name="joint_3" type="continuous">
    <parent link="half_arm_1_link"/>
    <child link="half_arm_2_link"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.39"/>
  </joint>
  <link name="half_arm_2_link">
    <inertial>
      <origin xyz="-0.000044 -0.006641 -0.117892" rpy="0 0.4 -0.3"/>
      <mass value="1.1636"/>
      <inertia ixx="0.010932" ixy="0" ixz="-0.000007" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/half_arm_2_link.STL"/></geometry>
    </visual>
  </link>
  <!-- An adapter plate between the upper arm and the elbow: a fixed joint with a mass. -->
  <joint name="elbow_adapter_joint" type="fixed">
    <parent link="half_arm_2_link"/>
    <child link="elbow_adapter"/>
    <origin xyz="0 0.003 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="elbow_adapter">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0.2 0.1 0.3"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00015"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/elbow_adapter.dae" scale="0.001 0.001 0.001"/></geometry>
    </visual>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="elbow_adapter"/>
    <child link="forearm_link"/>
    <origin xyz="0 0.003375 -0.11038" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.66" upper="2.66" effort="39" velocity="1.39"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.000018 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.9302"/>
      <inertia ixx="0.008147" ixy="-0.000001" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/forearm_link.STL"/></geometry>
    </visual>
  </link>
  <!-- A mounting frame turned a quarter turn: a fixed joint with a rotation, massless. -->
  <joint name="wrist_mount_joint" type="fixed">
    <parent link="forearm_link"/>
    <child link="wrist_mount"/>
    <origin xyz="0 -0.1 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="wrist_mount">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint_5" type="continuous">
    <parent link="wrist_mount"/>
    <child link="spherical_wrist_1_link"/>
    <origin xyz="-0.10843 0 -0.006375" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.22"/>
  </joint>
  <link name="spherical_wrist_1_link">
    <inertial>
      <origin xyz="0.000001 -0.009432 -0.063883" rpy="-0.25 0 0.15"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
    <collision>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/spherical_wrist_1_link.STL"/></geometry>
    </collision>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="spherical_wrist_1_link"/>
    <child link="spherical_wrist_2_link"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.23" upper="2.23" effort="9" velocity="1.22"/>
  </joint>
  <link name="spherical_wrist_2_link">
    <inertial>
      <origin xyz="0.000001 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.6781"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
  </link>
  <joint name="joint_7" type="continuous">
    <parent link="spherical_wrist_2_link"/>
    <child link="bracelet_link"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.22"/>
  </joint>
  <link name="bracelet_link">
    <inertial>
      <origin xyz="-0.000093 0.000132 -0.022905" rpy="0 0 0"/>
      <mass value="0.5006"/>
      <inertia ixx="0.000587" ixy="0.000003" ixz="0.000003" iyy="0.000369" iyz="-0.000118" izz="0.000609"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/bracelet_link.STL"/></geometry>
    </visual>
  </link>
  <!-- A camera on the bracelet, off the chain to the tool: not part of the arm's model. -->
  <joint name="camera_joint" type="fixed">
    <parent link="bracelet_link"/>
    <child link="camera_link"/>
    <origin xyz="0 0.06 -0.03" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="camera_link"/>
  <joint name="end_effector_joint" type="fixed">
    <parent link="bracelet_link"/>
    <child link="end_effector_link"/>
    <origin xyz="0 0 -0.061525" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="end_effector_link">
    <inertial>
      <origin xyz="0.01 0 0.05" rpy="0.4 0.3 -0.6"/>
      <mass value="0.45"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0002"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://minorctl_test_arm7/meshes/gripper.dae"/></geometry>
    </visual>
  </link>
  <joint name="tool_frame_joint" type="fixed">
    <parent link="end_effector_link"/>
    <child link="tool_frame"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>
  <link name="tool_frame"/>
</robot>
