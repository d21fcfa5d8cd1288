<?xml version="1.0"?>
<!-- The robot of dh.toml: each link frame is the DH frame of the same number. Quarter turns
     are written as 1.5707963267949, as URDF exporters do. -->
<robot name="three_ways">
  <link name="platform">
    <inertial>
      <origin xyz="-0.25 0.01 -0.1"/>
      <mass value="60"/>
      <inertia ixx="2.1" ixy="0.05" ixz="-0.1" iyy="3.4" iyz="0.02" izz="4.6"/>
    </inertial>
  </link>
  <link name="shoulder">
    <inertial>
      <origin xyz="0.01 0.08 -0.02"/>
      <mass value="4"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.02" iyz="-0.002" izz="0.025"/>
    </inertial>
  </link>
  <link name="lift_link"/>
  <link name="upper_arm">
    <inertial>
      <origin xyz="-0.2 0 0.03"/>
      <mass value="3"/>
      <inertia ixx="0.005" ixy="0.0005" ixz="0.001" iyy="0.045" iyz="0" izz="0.044"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 -0.01 0.12"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0.0002" iyy="0.021" iyz="0.0001" izz="0.003"/>
    </inertial>
  </link>
  <link name="wrist">
    <inertial>
      <origin xyz="0.01 0.02 0.05"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0.00001" ixz="0" iyy="0.0012" iyz="0.00002" izz="0.0008"/>
    </inertial>
  </link>
  <joint name="pan" type="revolute">
    <parent link="platform"/><child link="shoulder"/>
    <origin xyz="0 0 0.25" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="lift" type="revolute">
    <parent link="shoulder"/><child link="lift_link"/>
    <origin rpy="0 0 -1.5707963267949"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="upper_arm_weld" type="fixed">
    <parent link="lift_link"/><child link="upper_arm"/>
    <origin xyz="0.4 0 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin rpy="1.5707963267949 0 1.5707963267949"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="roll" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0 0 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
</robot>
