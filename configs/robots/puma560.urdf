<?xml version="1.0"?>
<!-- Unimation PUMA 560: a 6-DoF industrial arm, as a URDF (kinematics and link inertias; the
     overlay puma560.yaml adds the drives, joint flexibility, friction, actuators, encoders and
     gravity). Units: SI (m, rad, kg, kg m^2).

     Source of the numbers: the standard Denavit-Hartenberg model of P. Corke's Robotics Toolbox
     for MATLAB, mdl_puma560.m (parameters "of 8/95"), from P. Corke, B. Armstrong-Helouvry,
     "A search for consensus among model parameters reported for the PUMA 560 robot", IEEE ICRA
     1994, whose inertial parameters are those of B. Armstrong, O. Khatib, J. Burdick, "The
     explicit dynamic model and inertial parameters of the PUMA 560 arm", IEEE ICRA 1986 (the
     masses 17.4, 4.8, 0.82, 0.34, 0.09 kg were cross-checked against the toolbox's modified-DH
     model mdl_puma560akb.m of the 1986 paper; they agree):

       joint  d (m)    a (m)   alpha   m (kg)  r = centre of mass in DH frame i (m)  Ixx, Iyy, Izz (kg m^2)
       1      0        0        pi/2   0       (0, 0, 0)                             0, 0.35, 0
       2      0        0.4318   0      17.4    (-0.3638, 0.006, 0.2275)              0.13, 0.524, 0.539
       3      0.15005  0.0203  -pi/2   4.8     (-0.0203, -0.0141, 0.070)             0.066, 0.086, 0.0125
       4      0.4318   0        pi/2   0.82    (0, 0.019, 0)                         1.8e-3, 1.3e-3, 1.8e-3
       5      0        0       -pi/2   0.34    (0, 0, 0)                             0.3e-3, 0.4e-3, 0.3e-3
       6      0        0        0      0.09    (0, 0, 0.032)                         0.15e-3, 0.15e-3, 0.04e-3
     (products of inertia 0; inertia about the centre of mass, DH frame i axes), joint limits
     (deg) -160..160, -225..45, -45..225, -110..170, -100..100, -266..266 (the toolbox's, from
     Wang and Chen, IEEE Trans. RA 7(4), 1991).

     Conversion (standard DH, T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)): URDF link i's frame is
     DH frame i-1 turned by q_i about its z axis (the joint axis), so joint i+1's origin in link
     i's frame is xyz = (a_i, 0, d_i), rpy = (alpha_i, 0, 0); link i's inertial frame is DH frame
     i moved to the centre of mass: xyz = (a_i, 0, d_i) + Rx(alpha_i) r_i, rpy = (alpha_i, 0, 0),
     with the table's moments. tool0 is DH frame 6 (massless).

     ASSUMED (the table's values are not those of a rigid body, which pbtune requires):
     - link 1: the table gives m1 = 0 ("Armstrong found no value for it"; its centre of mass is
       on the fixed joint-1 axis, so m1 does not enter M, C or g) and only the moment 0.35 about
       the joint axis. Here m1 = 1 kg at that point and Ixx = Izz = 0.18 (about axes normal to the
       joint axis: they never act, link 1 turns about a fixed axis), so the tensor is physical.
     - link 3: Iyy = 0.086 exceeds Ixx + Izz = 0.0785 (no body has such moments; the 1986 paper's
       moment about the same axis is 0.066). Ixx is raised from 0.066 to 0.0735, the smallest
       change that makes the tensor physical (Iyy = 0.086, the moment about the joint-3 axis, kept).
     - effort: the maximum joint torques widely quoted for the PUMA 560 (97.6, 186.4, 89.4, 24.2,
       20.1, 21.3 N m, attributed to the 1986 paper and to NASA-CR-192756; neither checked here);
       velocity: 3 rad/s on every joint (placeholder; pbtune does not use it). -->
<robot name="puma560">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792527" upper="2.792527" effort="97.6" velocity="3.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.18" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0.18"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.926991" upper="0.785398" effort="186.4" velocity="3.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="3.926991" effort="89.4" velocity="3.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.0735" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862" upper="2.967060" effort="24.2" velocity="3.0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.4508" rpy="1.5707963267948966 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745329" upper="1.745329" effort="20.1" velocity="3.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642576" upper="4.642576" effort="21.3" velocity="3.0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="0.00004"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="link6"/><child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
