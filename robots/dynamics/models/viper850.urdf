<?xml version="1.0"?>
<!-- viper850: 6 revolute joints, written by vistask::robots::to_urdf.
     Source of the values: Adept's 28 kg total, 22 kg spread over the moving links (8, 6, 4, 2.5, 1, 0.5 kg) as uniform cylinders of radius 0.06 m between the DH origins; torque limits and viscous friction vistask choices (the torque limits at least twice the largest gravity torque).
     Link k's frame is DH frame k-1 turned by joint k; each inertial's origin is DH
     frame k, in which the centre of mass and the inertia are given. -->
<robot name="viper850">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="150" velocity="2"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.0375 0 0.1675" rpy="-1.57079632679 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.082360323858" ixy="0.0152149978787" ixz="0" iyy="0.0178063428087" iyz="0" izz="0.0857666666667"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.075 0 0.335" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.31612557879" upper="0.785398163397" effort="150" velocity="2"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.1825 0 0" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.0108" ixy="0" ixz="0" iyy="0.0720125" iyz="0" izz="0.0720125"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.365 0 0" rpy="0 0 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.506145483078" upper="4.46804288511" effort="80" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.045 0 0" rpy="-1.57079632679 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0072" ixy="0" ixz="0" iyy="0.0063" iyz="0" izz="0.0063"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.09 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.31612557879" upper="3.31612557879" effort="20" velocity="2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.2025" rpy="1.57079632679 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.036421875" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.036421875"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.405" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="20" velocity="2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00144" ixy="0" ixz="0" iyy="0.00144" iyz="0" izz="0.00144"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="10" velocity="2"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.0908" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00182410666667" ixy="0" ixz="0" iyy="0.00182410666667" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="link6"/>
    <child link="ee"/>
    <origin xyz="0 0 0.1816" rpy="0 0 0"/>
  </joint>
  <link name="ee"/>
</robot>
