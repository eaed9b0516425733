<?xml version="1.0"?>
<!-- kinova_jaco2_j2n6s300: 6 revolute joints, written by vistask::robots::to_urdf.
     Source of the values: link masses of Kinova's j2n6s300 description (kinova-ros); uniform cylinders of radius 0.04 m between the DH origins; torque limits the KA-75+ and KA-58 peak torques; viscous friction a vistask choice.
     Link k's frame is DH frame k-1 turned by joint k; each inertial's origin is DH
     frame k, in which the centre of mass and the inertia are given. -->
<robot name="kinova_jaco2_j2n6s300">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="3.14159265359 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="30.5" velocity="0.628318530718"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 -0.13775" rpy="-1.57079632679 0 0"/>
      <mass value="0.7477"/>
      <inertia ixx="0.00502829807708" ixy="0" ixz="0" iyy="0.00059816" iyz="0" izz="0.00502829807708"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 -0.2755" rpy="0 -1.57079632679 -1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.79159265359" upper="5.49159265359" effort="30.5" velocity="0.628318530718"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.205 0 0" rpy="3.14159265359 0 0"/>
      <mass value="0.99"/>
      <inertia ixx="0.000792" ixy="0" ixz="0" iyy="0.01426425" iyz="0" izz="0.01426425"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.41 0 0" rpy="3.14159265359 0 -1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.49159265359" upper="5.79159265359" effort="30.5" velocity="0.628318530718"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 -0.0049" rpy="1.57079632679 0 0"/>
      <mass value="0.6763"/>
      <inertia ixx="0.000432832" ixy="0" ixz="0" iyy="0.000432832" iyz="0" izz="0.000432832"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 -0.0098" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="6.8" velocity="0.837758040957"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.125040827473" rpy="1.0471975512 0 0"/>
      <mass value="0.1785"/>
      <inertia ixx="0.00100169490785" ixy="0" ixz="0" iyy="0.000357523726962" iyz="-0.000371912404688" izz="0.000786971180886"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 -0.250081654947" rpy="-1.0471975512 0 -3.14159265359"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="6.8" velocity="0.837758040957"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 -0.042781654947" rpy="1.0471975512 0 0"/>
      <mass value="0.1785"/>
      <inertia ixx="0.000180301065" ixy="0" ixz="0" iyy="0.00015217526625" iyz="-1.62384374795e-05" izz="0.00017092579875"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 -0.0855633098939" rpy="-0.292160743246 -1.02145483678 1.90983351777"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" effort="6.8" velocity="0.837758040957"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 -0.101390827473" rpy="3.14159265359 0 0"/>
      <mass value="0.787"/>
      <inertia ixx="0.00301161287265" ixy="0" ixz="0" iyy="0.00301161287265" iyz="0" izz="0.0006296"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="link6"/>
    <child link="ee"/>
    <origin xyz="0 0 -0.202781654947" rpy="3.14159265359 0 0"/>
  </joint>
  <link name="ee"/>
</robot>
