<?xml version="1.0"?>
<robot name="synthetic">
  <link name="base">
    <inertial><origin xyz="0.01 -0.02 0.03" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.025"/></inertial>
  </link>
  <joint name="j_rev" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-1" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.05 0.01 -0.1" rpy="0.5 0.4 -0.3"/><mass value="1.2"/>
      <inertia ixx="0.011" ixy="0.0007" ixz="0.0004" iyy="0.009" iyz="-0.0006" izz="0.006"/></inertial>
  </link>
  <joint name="j_pri" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 -0.2" rpy="0 0.2 0"/><axis xyz="0 -1 0"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0 0.02 0" rpy="0 0 0.7"/><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="j_cont" type="continuous">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.03 0 0.04" rpy="-0.4 0 0.9"/><axis xyz="0 0 -1"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="f_a" type="fixed"><parent link="l3"/><child link="frame_only"/>
    <origin xyz="0.2 0 0" rpy="0 0 1.0"/></joint>
  <link name="frame_only"/>
  <joint name="f_b" type="fixed"><parent link="frame_only"/><child link="tip"/>
    <origin xyz="0 0.1 0" rpy="0.2 0.3 0.4"/></joint>
  <link name="tip">
    <inertial><origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/><mass value="0.3"/>
      <inertia ixx="0.0009" ixy="0.0001" ixz="0" iyy="0.0008" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="j_side" type="revolute">
    <parent link="base"/><child link="side"/>
    <origin xyz="-0.1 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
  <link name="side">
    <inertial><origin xyz="0 -0.1 0" rpy="0 0 0"/><mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002"/></inertial>
  </link>
</robot>
