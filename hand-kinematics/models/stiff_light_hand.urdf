<?xml version="1.0"?>
<!-- Stiff light test hand (issue 10): three 3-joint fingers whose distal links weigh 3 g
     with a rotational inertia of ~1e-7 kg m^2 about the joint (3.6e-8 about the centre of
     mass + 3 g x (4 mm)^2 = 8.4e-8), and damping 0.1 N m s/rad on every joint: the damping
     rate b / M of the distal joint is ~1e6 1/s, so explicit steps must stay below ~3 us.
     Written by hand for hand-dynamics/tests/implicit_integrator.rs; no armature (URDF has none). -->
<robot name="stiff_light_hand">
  <link name="palm">
    <inertial>
      <origin xyz="0.02 0.01 0.0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0.0" ixz="0.0" iyy="1e-5" iyz="0.0" izz="1e-5"/>
    </inertial>
  </link>
  <link name="index_proximal">
    <inertial>
      <origin xyz="0.015 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2e-08" ixy="0.0" ixz="0.0" iyy="7.5e-07" iyz="0.0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="index_j1" type="revolute">
    <parent link="palm"/>
    <child link="index_proximal"/>
    <origin xyz="0.04 0.02 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3" upper="0.3" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="index_middle">
    <inertial>
      <origin xyz="0.01 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1e-08" ixy="0.0" ixz="0.0" iyy="1.7e-07" iyz="0.0" izz="1.7e-07"/>
    </inertial>
  </link>
  <joint name="index_j2" type="revolute">
    <parent link="index_proximal"/>
    <child link="index_middle"/>
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="index_distal">
    <inertial>
      <origin xyz="0.004 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="5e-09" ixy="0.0" ixz="0.0" iyy="3.6e-08" iyz="0.0" izz="3.6e-08"/>
    </inertial>
  </link>
  <joint name="index_j3" type="revolute">
    <parent link="index_middle"/>
    <child link="index_distal"/>
    <origin xyz="0.02 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="index_tip"/>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal"/>
    <child link="index_tip"/>
    <origin xyz="0.012 0.0 0.0" rpy="0 0 0"/>
  </joint>
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0.015 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2e-08" ixy="0.0" ixz="0.0" iyy="7.5e-07" iyz="0.0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="middle_j1" type="revolute">
    <parent link="palm"/>
    <child link="middle_proximal"/>
    <origin xyz="0.04 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3" upper="0.3" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="middle_middle">
    <inertial>
      <origin xyz="0.01 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1e-08" ixy="0.0" ixz="0.0" iyy="1.7e-07" iyz="0.0" izz="1.7e-07"/>
    </inertial>
  </link>
  <joint name="middle_j2" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle"/>
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="middle_distal">
    <inertial>
      <origin xyz="0.004 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="5e-09" ixy="0.0" ixz="0.0" iyy="3.6e-08" iyz="0.0" izz="3.6e-08"/>
    </inertial>
  </link>
  <joint name="middle_j3" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_distal"/>
    <origin xyz="0.02 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="middle_tip"/>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal"/>
    <child link="middle_tip"/>
    <origin xyz="0.012 0.0 0.0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0.015 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2e-08" ixy="0.0" ixz="0.0" iyy="7.5e-07" iyz="0.0" izz="7.5e-07"/>
    </inertial>
  </link>
  <joint name="thumb_j1" type="revolute">
    <parent link="palm"/>
    <child link="thumb_proximal"/>
    <origin xyz="0.0 0.03 0.0" rpy="0 0 1.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="thumb_middle">
    <inertial>
      <origin xyz="0.01 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1e-08" ixy="0.0" ixz="0.0" iyy="1.7e-07" iyz="0.0" izz="1.7e-07"/>
    </inertial>
  </link>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_middle"/>
    <origin xyz="0.03 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0.004 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="5e-09" ixy="0.0" ixz="0.0" iyy="3.6e-08" iyz="0.0" izz="3.6e-08"/>
    </inertial>
  </link>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_middle"/>
    <child link="thumb_distal"/>
    <origin xyz="0.02 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="1.6" effort="10" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <link name="thumb_tip"/>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal"/>
    <child link="thumb_tip"/>
    <origin xyz="0.012 0.0 0.0" rpy="0 0 0"/>
  </joint>
</robot>
