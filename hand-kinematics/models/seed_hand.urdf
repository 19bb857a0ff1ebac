<?xml version="1.0"?>
<!-- written by hand-kinematics from model `seed_hand` -->
<robot name="seed_hand">
  <link name="palm">
    <inertial>
      <origin xyz="0.0 0.0 -0.012" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000190625" ixy="0.0" ixz="0.0" iyy="0.00016999999999999999" iyz="0.0" izz="0.000340625"/>
    </inertial>
    <collision name="palm">
      <origin xyz="0.0 0.0 -0.012" rpy="0.0 0.0 0.0"/>
      <geometry>
        <box size="0.08 0.085 0.02"/>
      </geometry>
    </collision>
  </link>
  <link name="thumb_j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="thumb_j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j1" type="revolute">
    <parent link="palm"/>
    <child link="thumb_j1_link"/>
    <origin xyz="-0.02 0.048 0.005" rpy="1.0471975511965976 0.0 0.8726646259971648"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="thumb_j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="thumb_j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j2" type="revolute">
    <parent link="thumb_j1_link"/>
    <child link="thumb_j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="thumb_j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="thumb_j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j3" type="revolute">
    <parent link="thumb_j2_link"/>
    <child link="thumb_j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="thumb_j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.0416666666666664e-8" ixy="0.0" ixz="0.0" iyy="3.0416666666666664e-8" iyz="0.0" izz="4e-8"/>
    </inertial>
    <collision name="thumb_j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.004" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="thumb_j4" type="revolute">
    <parent link="thumb_j3_link"/>
    <child link="thumb_j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="index_j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="index_j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="index_j1" type="revolute">
    <parent link="palm"/>
    <child link="index_j1_link"/>
    <origin xyz="0.045 0.027 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="index_j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="index_j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="index_j2" type="revolute">
    <parent link="index_j1_link"/>
    <child link="index_j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="index_j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="index_j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="index_j3" type="revolute">
    <parent link="index_j2_link"/>
    <child link="index_j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="index_j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.0416666666666664e-8" ixy="0.0" ixz="0.0" iyy="3.0416666666666664e-8" iyz="0.0" izz="4e-8"/>
    </inertial>
    <collision name="index_j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.004" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="index_j4" type="revolute">
    <parent link="index_j3_link"/>
    <child link="index_j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="middle_j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="middle_j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="middle_j1" type="revolute">
    <parent link="palm"/>
    <child link="middle_j1_link"/>
    <origin xyz="0.045 0.009000000000000001 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="middle_j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="middle_j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="middle_j2" type="revolute">
    <parent link="middle_j1_link"/>
    <child link="middle_j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="middle_j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="middle_j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="middle_j3" type="revolute">
    <parent link="middle_j2_link"/>
    <child link="middle_j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="middle_j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.0416666666666664e-8" ixy="0.0" ixz="0.0" iyy="3.0416666666666664e-8" iyz="0.0" izz="4e-8"/>
    </inertial>
    <collision name="middle_j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.004" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="middle_j4" type="revolute">
    <parent link="middle_j3_link"/>
    <child link="middle_j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="ring_j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="ring_j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="ring_j1" type="revolute">
    <parent link="palm"/>
    <child link="ring_j1_link"/>
    <origin xyz="0.045 -0.009000000000000001 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="ring_j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="ring_j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="ring_j2" type="revolute">
    <parent link="ring_j1_link"/>
    <child link="ring_j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="ring_j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="ring_j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="ring_j3" type="revolute">
    <parent link="ring_j2_link"/>
    <child link="ring_j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="ring_j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.0416666666666664e-8" ixy="0.0" ixz="0.0" iyy="3.0416666666666664e-8" iyz="0.0" izz="4e-8"/>
    </inertial>
    <collision name="ring_j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.004" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="ring_j4" type="revolute">
    <parent link="ring_j3_link"/>
    <child link="ring_j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="little_j1_link">
    <inertial>
      <origin xyz="0.0 0.0 0.005" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.0291666666666669e-7" ixy="0.0" ixz="0.0" iyy="1.0291666666666669e-7" iyz="0.0" izz="1.2250000000000002e-7"/>
    </inertial>
    <collision name="little_j1_link">
      <origin xyz="0.0 0.0 0.005" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <joint name="little_j1" type="revolute">
    <parent link="palm"/>
    <child link="little_j1_link"/>
    <origin xyz="0.045 -0.027 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.3490658503988659" upper="0.3490658503988659" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="little_j2_link">
    <inertial>
      <origin xyz="0.014999999999999998 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4.900000000000002e-7" ixy="0.0" ixz="0.0" iyy="1.745e-6" iyz="0.0" izz="1.745e-6"/>
    </inertial>
    <collision name="little_j2_link">
      <origin xyz="0.015 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.03"/>
      </geometry>
    </collision>
  </link>
  <joint name="little_j2" type="revolute">
    <parent link="little_j1_link"/>
    <child link="little_j2_link"/>
    <origin xyz="0.0 0.0 0.01" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="little_j3_link">
    <inertial>
      <origin xyz="0.0125 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.675000000000001e-7" ixy="0.0" ixz="0.0" iyy="9.65e-7" iyz="0.0" izz="9.65e-7"/>
    </inertial>
    <collision name="little_j3_link">
      <origin xyz="0.0125 0.0 0.0" rpy="0.0 1.5707963267948966 0.0"/>
      <geometry>
        <capsule radius="0.007" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="little_j3" type="revolute">
    <parent link="little_j2_link"/>
    <child link="little_j3_link"/>
    <origin xyz="0.03 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="little_j4_link">
    <inertial>
      <origin xyz="0.0 0.0 0.0025" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.0416666666666664e-8" ixy="0.0" ixz="0.0" iyy="3.0416666666666664e-8" iyz="0.0" izz="4e-8"/>
    </inertial>
    <collision name="little_j4_link">
      <origin xyz="0.0 0.0 0.0025" rpy="0.0 0.0 0.0"/>
      <geometry>
        <capsule radius="0.004" length="0.005"/>
      </geometry>
    </collision>
  </link>
  <joint name="little_j4" type="revolute">
    <parent link="little_j3_link"/>
    <child link="little_j4_link"/>
    <origin xyz="0.025 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="1.7976931348623157e308" velocity="1.7976931348623157e308"/>
  </joint>
  <link name="thumb_tip"/>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_j4_link"/>
    <child link="thumb_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="index_tip"/>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_j4_link"/>
    <child link="index_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="middle_tip"/>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_j4_link"/>
    <child link="middle_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="ring_tip"/>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_j4_link"/>
    <child link="ring_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
  <link name="little_tip"/>
  <joint name="little_tip_joint" type="fixed">
    <parent link="little_j4_link"/>
    <child link="little_tip"/>
    <origin xyz="0.0 0.0 0.005" rpy="-1.5707963267948966 0.0 0.0"/>
  </joint>
</robot>
