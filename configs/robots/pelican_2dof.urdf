<?xml version="1.0"?>
<!-- The Pelican: a vertical 2-DoF direct-drive arm (CICESE, Ensenada, Mexico), rigid joints, as a
     URDF (kinematics and link inertias; the overlay pelican_2dof.yaml adds friction, actuators,
     encoders and gravity). Units: SI (m, kg, kg m^2).

     Source: R. Kelly, V. Santibanez, A. Loria, "Control of Robot Manipulators in Joint Space",
     Springer 2005, Table 5.1 (physical parameters of the Pelican prototype):
       l1 = 0.26 m, l2 = 0.26 m, lc1 = 0.0983 m, lc2 = 0.0229 m,
       m1 = 6.5225 kg, m2 = 2.0458 kg, I1 = 0.1213 kg m^2, I2 = 0.0116 kg m^2, g = 9.81 m/s^2.
     What was verified: the book itself was not at hand; the nine values were cross-checked
     against about ten public simulations of the Pelican that cite the book (MATLAB, Python and
     C++ code on GitHub): they agree on every value except one C++ file (m1 = 6.5525) and one
     Python project (I2 = 0.01616), read here as typos.

     Geometry (the book's convention): the arm moves in a vertical plane, both joint
     axes horizontal and parallel, q measured from the downward vertical, so that
       g(q) = [(m1 lc1 + m2 l1) g sin q1 + m2 lc2 g sin(q1 + q2);  m2 lc2 g sin(q1 + q2)],
       M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 cos q2) + I1 + I2.
     Here: base z up (the overlay's gravity [0, 0, -9.81]), the joint axes along +y, each link
     pointing along its frame's -z (down at q = 0), its centre of mass on that line.
     I1, I2 are the moments about the axis normal to the plane through the centre of mass (iyy).
     ixx, izz are ASSUMED (they never act: the motion stays in the x-z plane and every axis is
     along y), chosen to make the tensors physical (each moment at most the sum of the others).
     The direct-drive rotors are part of m_i, I_i (the book's parameters are of the prototype as
     built), so the overlay gives no motor inertia. The tool frame is massless. -->
<robot name="pelican_2dof">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- lower/upper ASSUMED (mechanical stops not in the table); effort: see the overlay -->
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="6.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.0983" rpy="0 0 0"/>  <!-- lc1 along the link -->
      <mass value="6.5225"/>                    <!-- m1 -->
      <inertia ixx="0.1213" ixy="0" ixz="0" iyy="0.1213" iyz="0" izz="0.01"/>  <!-- iyy = I1 -->
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>      <!-- l1 -->
    <axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="15" velocity="6.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 -0.0229" rpy="0 0 0"/>  <!-- lc2 -->
      <mass value="2.0458"/>                    <!-- m2 -->
      <inertia ixx="0.0116" ixy="0" ixz="0" iyy="0.0116" iyz="0" izz="0.001"/>  <!-- iyy = I2 -->
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link2"/>
    <child link="tool0"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>      <!-- l2: the tip -->
  </joint>
  <link name="tool0"/>
</robot>
