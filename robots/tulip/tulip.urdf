<?xml version="1.0"?>
<!-- TULip (Tech United Eindhoven, 2012). Estimated model: robots/tulip/README.md says how each number was derived. -->
<robot name="tulip">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.2548" iyy="0.2088" izz="0.1108" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.18 0.28 0.46"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.18 0.28 0.46"/></geometry>
    </collision>
  </link>
  <link name="imu"/>
  <joint name="imu_joint" type="fixed">
    <parent link="torso"/>
    <child link="imu"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="neck">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="4.625e-05" iyy="4.625e-05" izz="6.25e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="head_yaw" type="revolute">
    <parent link="torso"/>
    <child link="neck"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="9.72" velocity="10.7861"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0.08" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00483333" iyy="0.0039" izz="0.00333333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.12 0.16 0.18"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.12 0.16 0.18"/></geometry>
    </collision>
  </link>
  <joint name="head_pitch" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785398" upper="1.0472" effort="9.72" velocity="10.7861"/>
  </joint>
  <link name="left_camera"/>
  <joint name="left_camera_joint" type="fixed">
    <parent link="head"/>
    <child link="left_camera"/>
    <origin xyz="0.06 0.035 0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_camera"/>
  <joint name="right_camera_joint" type="fixed">
    <parent link="head"/>
    <child link="right_camera"/>
    <origin xyz="0.06 -0.035 0.1" rpy="0 0 0"/>
  </joint>
  <link name="left_arm">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0174825" iyy="0.0174825" izz="0.000405" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_arm"/>
    <origin xyz="0 0.17 0.34" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="3.14159" effort="9.72" velocity="10.7861"/>
  </joint>
  <link name="right_arm">
    <inertial>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0174825" iyy="0.0174825" izz="0.000405" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_arm"/>
    <origin xyz="0 -0.17 0.34" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="3.14159" effort="9.72" velocity="10.7861"/>
  </joint>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00036" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0.09 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523599" upper="0.785398" effort="20.5128" velocity="13.9785"/>
  </joint>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000833333" iyy="0.000833333" izz="0.00106667" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.785398" effort="40.2264" velocity="6.66999"/>
  </joint>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0203883" iyy="0.0199767" izz="0.00392167" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.29"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.29"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3561944902" upper="0.523599" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.0145983" iyy="0.0143292" izz="0.00229583" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.29"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.29"/></geometry>
    </collision>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6179938780" effort="40.2264" velocity="6.66999"/>
  </joint>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000173333" iyy="0.000173333" izz="0.00024" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.04"/></geometry>
    </collision>
  </link>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_link"/>
    <origin xyz="0 0 -0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="0.785398" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.02 0 -0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00133333" iyy="0.00416667" izz="0.00523333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.22 0.12 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.22 0.12 0.03"/></geometry>
    </collision>
  </link>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="left_sole"/>
  <joint name="left_sole_joint" type="fixed">
    <parent link="left_foot"/>
    <child link="left_sole"/>
    <origin xyz="0.02 0 -0.07" rpy="0 0 0"/>
  </joint>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00036" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.09 -0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.523599" effort="20.5128" velocity="13.9785"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000833333" iyy="0.000833333" izz="0.00106667" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785398" upper="0.436332" effort="40.2264" velocity="6.66999"/>
  </joint>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0203883" iyy="0.0199767" izz="0.00392167" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.29"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.29"/></geometry>
    </collision>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3561944902" upper="0.523599" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.0145983" iyy="0.0143292" izz="0.00229583" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.29"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><box size="0.08 0.09 0.29"/></geometry>
    </collision>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6179938780" effort="40.2264" velocity="6.66999"/>
  </joint>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000173333" iyy="0.000173333" izz="0.00024" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.04"/></geometry>
    </collision>
  </link>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_link"/>
    <origin xyz="0 0 -0.29" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="0.785398" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.02 0 -0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00133333" iyy="0.00416667" izz="0.00523333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.22 0.12 0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
      <geometry><box size="0.22 0.12 0.03"/></geometry>
    </collision>
  </link>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="31.08" velocity="9.22581"/>
  </joint>
  <link name="right_sole"/>
  <joint name="right_sole_joint" type="fixed">
    <parent link="right_foot"/>
    <child link="right_sole"/>
    <origin xyz="0.02 0 -0.07" rpy="0 0 0"/>
  </joint>
</robot>
