<?xml version="1.0"?>
<!-- barrett_wam: 7 revolute joints, written by vistask::robots::to_urdf.
     Source of the values: Barrett WAM Inertial Specifications (Sept. 2008) via libbarrett wam7w.conf; torque limits its control_signal_limit plus the largest gravity torque; viscous friction a vistask choice.
     Link k's frame is DH frame k-1 turned by joint k; each inertial's origin is DH
     frame k, in which the centre of mass and the inertia are given. -->
<robot name="barrett_wam">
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
    <limit lower="-2.6" upper="2.6" effort="25" velocity="1.5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.00443 -0.00066 -0.12189" rpy="-1.57079632679 0 0"/>
      <mass value="10.7677"/>
      <inertia ixx="0.13488033" ixy="-0.00213041" ixz="-0.00012485" iyy="0.11328369" iyz="0.00068555" izz="0.0904633"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="1.5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="-0.00237 -0.01542 0.03106" rpy="1.57079632679 0 0"/>
      <mass value="3.8749"/>
      <inertia ixx="0.02140958" ixy="0.00027172" ixz="2.461e-05" iyy="0.01377875" iyz="-0.0018192" izz="0.01558906"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="25" velocity="1.5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.00674 3e-05 0.34249" rpy="-1.57079632679 0 0"/>
      <mass value="1.8023"/>
      <inertia ixx="0.05911077" ixy="-0.00249612" ixz="7.38e-06" iyy="0.0032455" iyz="-1.767e-05" izz="0.05927043"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="25" velocity="1.5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.03946592 -0.11927695 6.822e-05" rpy="1.57079632679 0 0"/>
      <mass value="2.17266212"/>
      <inertia ixx="0.01067491" ixy="4.503e-05" ixz="-0.00135557" iyy="0.01058659" iyz="-0.00011002" izz="0.00282036"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.045 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="6" velocity="2.5"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="5.483e-05 0.00148493 0.27113714" rpy="-1.57079632679 0 0"/>
      <mass value="0.35655692"/>
      <inertia ixx="0.00037112" ixy="-8e-08" ixz="-3e-08" iyy="0.00019434" iyz="-1.613e-05" izz="0.00038209"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.3" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="6" velocity="2.5"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="-5.923e-05 -0.02419052 -0.01686123" rpy="1.57079632679 0 0"/>
      <mass value="0.40915886"/>
      <inertia ixx="0.00054889" ixy="1.9e-07" ixz="-1e-07" iyy="0.00023846" iyz="-4.43e-05" izz="0.00045133"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="2.5"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.00014836 7.252e-05 0.05664815" rpy="0 0 0"/>
      <mass value="0.0754827"/>
      <inertia ixx="3.911e-05" ixy="1.9e-07" ixz="0" iyy="3.877e-05" iyz="0" izz="7.614e-05"/>
    </inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="link7"/>
    <child link="ee"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="ee"/>
</robot>
