<?xml version="1.0"?>
<!-- The paper's planar arm (Sec. 4): three uniform thin rods of 1 m and 10 kg, each joint about z,
     each link along its x axis, the tool at the end of link 3. Gravity (9.81 m/s^2 along -y of the
     base) is not in a URDF: the programs give it to the engine. A thin rod has no moment about its
     own axis (ixx 0); that axis never turns in the plane, so it plays no part in the dynamics.
     The same model as paper_scenario() in lib/include/minorctl/core/experiment.hpp (checked by
     tests/engine, M(q) and the bias to 1e-12). -->
<robot name="planar3">
  <link name="base"/>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.83333333333333337" iyz="0" izz="0.83333333333333337"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.83333333333333337" iyz="0" izz="0.83333333333333337"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.83333333333333337" iyz="0" izz="0.83333333333333337"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link3"/>
    <child link="tip"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
