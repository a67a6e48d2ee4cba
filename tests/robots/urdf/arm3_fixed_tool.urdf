<?xml version="1.0"?>
<!-- A 3-joint arm in general joint frames for scara-sym's tests: a tilted mount and a massive
     column fixed to the world, a revolute joint, a fixed bracket whose link is merged into the
     first moving link, a continuous joint about a skew axis (0.6, 0.8, 0) with a non-right rpy,
     a prismatic joint along -z, a fixed sensor on a side branch (merged), and a fixed flange to a
     tool link; inertial frames rotated by non-right rpy, products of inertia, damping and friction. -->
<robot name="arm3">
  <link name="base"/>
  <joint name="mount" type="fixed">
    <parent link="base"/>
    <child link="column"/>
    <origin xyz="0.1 0.0 0.05" rpy="0.0 0.0 0.4"/>
  </joint>
  <link name="column">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="5.0"/>
      <inertia ixx="0.05" iyy="0.05" izz="0.02" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="column"/>
    <child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="2.0"/>
    <dynamics damping="0.2" friction="0.05"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.05 0.01 0.02" rpy="0.3 -0.2 0.1"/>
      <mass value="2.0"/>
      <inertia ixx="0.012" iyy="0.010" izz="0.008" ixy="0.001" ixz="-0.0005" iyz="0.0008"/>
    </inertial>
  </link>
  <joint name="bracket" type="fixed">
    <parent link="l1"/>
    <child link="l1b"/>
    <origin xyz="0.15 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="l1b">
    <inertial>
      <origin xyz="0.02 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="l1b"/>
    <child link="l2"/>
    <origin xyz="0.1 0.02 0" rpy="0 0.25 0"/>
    <axis xyz="0.6 0.8 0"/>
    <limit effort="20" velocity="3.0"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.12 0.0 0.01" rpy="0 0 0.5"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" iyy="0.006" izz="0.007" ixy="0.0003" ixz="0.0001" iyz="-0.0002"/>
    </inertial>
  </link>
  <joint name="j3" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.1" effort="100" velocity="0.5"/>
    <dynamics damping="2.0" friction="1.0"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0 0 -0.03"/>
      <mass value="0.6"/>
      <inertia ixx="0.0011" iyy="0.0012" izz="0.0004" ixy="0" ixz="0" iyz="0.00005"/>
    </inertial>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="l3"/>
    <child link="sensor"/>
    <origin xyz="0.03 0.01 0" rpy="0 0.7 0"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0.005 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" iyy="0.00003" izz="0.00003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="l3"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.05" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool"/>
</robot>
