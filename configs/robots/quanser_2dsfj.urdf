<?xml version="1.0"?>
<!-- Quanser 2-DoF serial flexible joint (2DSFJ), the rig of Hamada et al., IEEE L-CSS 2020, as a
     URDF (kinematics and link inertias; pbtune's overlay quanser_2dsfj.yaml adds the motors,
     springs, damping and friction). Units: SI (m, kg, kg m^2).

     Source of the numbers: Table I of the paper gives only the lumped link inertia parameters
       a1 = 0.068 kg m^2, a2 = 0.013 kg m^2, b = 0.018 kg m^2
     of M_u = [[a1 + a2 + 2 b cos q2, a2 + b cos q2], [a2 + b cos q2, a2]]. For a planar 2-link
     arm (joint axes z, centres of mass on the links' x axes)
       a1 = m1 lc1^2 + I1 + m2 l1^2,  a2 = m2 lc2^2 + I2,  b = m2 l1 lc2.
     The split into masses and lengths below is ASSUMED (the paper gives none; any split with
     these three sums has the same dynamics in the horizontal plane):
       m1 = 1.0 kg, lc1 = 0.09 m, I1 (izz) = 0.0275 kg m^2  ->  m1 lc1^2 + I1 = 0.0356
       l1 = 0.18 m, m2 = 1.0 kg, lc2 = 0.10 m, I2 (izz) = 0.003 kg m^2
       -> a1 = 0.0356 + 0.0324 = 0.068, a2 = 0.010 + 0.003 = 0.013, b = 0.018.
     ixx, iyy are ASSUMED (they never act: the arm moves in the horizontal plane), chosen to make
     the tensors physical (triangle inequality). The rig is horizontal: gravity along the joint
     axes (the overlay's gravity [0, 0, -9.81]) exerts no joint torque. -->
<robot name="quanser_2dsfj">
  <link name="base_link"/>
  <joint name="joint1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.09 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0275" iyz="0" izz="0.0275"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.10 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/>
    </inertial>
  </link>
</robot>
