<?xml version="1.0"?>
<!-- A double pendulum for scara-sym's tests: joint 1 about y, joint 2 without an <axis> (URDF's
     default, x); links 0.5 m and 0.4 m, masses 1.0 and 0.7 kg, slender-rod inertias. -->
<robot name="pendulum2">
  <link name="world"/>
  <joint name="shoulder" type="revolute">
    <parent link="world"/>
    <child link="upper"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="30" velocity="5"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.25"/>
      <mass value="1.0"/>
      <inertia ixx="0.0210" iyy="0.0210" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 -0.5"/>
    <limit lower="-3.14" upper="3.14" effort="20" velocity="5"/>
    <dynamics damping="0.05" friction="0.02"/>
  </joint>
  <link name="lower">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="0.7"/>
      <inertia ixx="0.0094" iyy="0.0094" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
