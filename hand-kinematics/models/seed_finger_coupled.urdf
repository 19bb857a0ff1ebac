<?xml version="1.0"?>
<!-- written by hand-kinematics from model `seed_finger_coupled` -->
<robot name="seed_finger_coupled">
  <link name="palm"/>
  <link name="j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="palm"/>
    <child link="j1_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="j1_link"/>
    <child link="j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="j2_link"/>
    <child link="j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="7.166666666666669e-8" ixy="0.0" ixz="0.0" iyy="7.166666666666669e-8" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="j4" type="revolute">
    <parent link="j3_link"/>
    <child link="j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.0471975511965976" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
    <mimic joint="j3" multiplier="0.6666666666666666" offset="0.0"/>
  </joint>
  <link name="finger_tip"/>
  <joint name="finger_tip_joint" type="fixed">
    <parent link="j4_link"/>
    <child link="finger_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
</robot>
