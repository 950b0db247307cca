<?xml version="1.0"?>
<!-- A small test robot for keel-codegen: a branching tree with a prismatic joint, non-axis-
     aligned revolute axes, a continuous joint, joint origins with rpy, <inertial> with rpy and
     off-diagonal terms, a fixed joint (merged), a massless link between two moving joints and
     a joint listed before its links. -->
<robot name="test_arm">
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0.01 -0.02 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.025" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0.1 0.01 0.02" rpy="0.3 -0.2 0.1"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="-0.0001" iyy="0.012" iyz="0.0003" izz="0.011"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="upper"/>
    <child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.3" effort="100" velocity="1"/>
  </joint>
  <link name="slider">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="slider"/>
    <child link="hand"/>
    <origin xyz="0.15 0.02 -0.01" rpy="0.2 0.1 -0.3"/>
    <axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="8"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.03 0.01 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/>
    <child link="tool"/>
    <origin xyz="0.06 0 0.01" rpy="0 1.2 0.3"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0.5 0 0.2"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.00025"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0.1 0.05" rpy="0.5 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0 0.1 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="sensor_joint" type="fixed">
    <parent link="fore"/>
    <child link="sensor"/>
    <origin xyz="0 0.05 0.02" rpy="0 0 0"/>
  </joint>
  <link name="sensor"/>
  <joint name="pivot" type="revolute">
    <parent link="fore"/>
    <child link="gimbal"/>
    <origin xyz="0 0.2 0" rpy="0 0 0.7"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  <link name="gimbal"/>
  <joint name="tilt" type="revolute">
    <parent link="gimbal"/>
    <child link="tip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.01 0.02 0.03" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
</robot>
