<?xml version="1.0"?>
<!-- A synthetic test chain (not a real robot; every number is made up to exercise the general
     case): 6 moving joints (4 revolute or continuous, 2 prismatic) with axes off the frame axes,
     joint origins with roll-pitch-yaw, inertial frames rotated and offset, full inertia tensors,
     a massive link on a fixed joint in the middle (lumped into its parent) and a massless tool
     frame on a fixed joint at the tip. Units: SI (m, rad, kg, kg m^2). Used by
     tests/urdf_plant_test.cpp (against orocos-kdl) and bench/chain_bench.cpp. -->
<robot name="test_chain6">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="base">
    <inertial><mass value="5.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.01 0.02 0.08" rpy="0.3 -0.2 0.1"/>
      <mass value="3.2"/>
      <inertia ixx="0.031" ixy="0.002" ixz="-0.001" iyy="0.027" iyz="0.0015" izz="0.018"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.12" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.5" upper="2.5" effort="80" velocity="3"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.2 0.01 -0.02" rpy="0 0.5 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.012" ixy="-0.001" ixz="0.0007" iyy="0.041" iyz="-0.0004" izz="0.039"/>
    </inertial>
  </link>
  <joint name="elbow_housing" type="fixed">
    <parent link="l2"/><child link="housing"/>
    <origin xyz="0.4 0 0" rpy="0 0 -0.7"/>
  </joint>
  <link name="housing">
    <inertial>
      <origin xyz="0 0.03 0" rpy="0.2 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="slide1" type="prismatic">
    <parent link="housing"/><child link="l3"/>
    <origin xyz="0.02 0.01 0" rpy="-0.3 0.1 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.3" effort="200" velocity="0.5"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.1 0 0.01" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.004" ixy="0.0003" ixz="0" iyy="0.011" iyz="0.0002" izz="0.012"/>
    </inertial>
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.25 0 0" rpy="0 -1.5707963267948966 0.2"/>
    <axis xyz="0.267261 0.534522 0.801784"/>
    <limit lower="-3" upper="3" effort="20" velocity="4"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="0 0.04 0.05" rpy="0.1 0.2 0.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.0015" ixy="0.0001" ixz="0.0002" iyy="0.0018" iyz="-0.0001" izz="0.001"/>
    </inertial>
  </link>
  <joint name="slide2" type="prismatic">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0.08 0.1" rpy="0.5 0 0"/>
    <axis xyz="0 -0.707107 0.707107"/>
    <limit lower="0" upper="0.1" effort="50" velocity="0.2"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0.01 0 0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="j6" type="continuous">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0.03 0 0.06" rpy="0 0.3 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="l6"/><child link="tool0"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
