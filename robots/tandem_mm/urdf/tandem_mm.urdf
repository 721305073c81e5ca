<?xml version="1.0"?>
<!-- Tandem mobile manipulator: holonomic base, torso lift, pan-tilt head with RGB-D camera, 7-DOF arm, parallel gripper. Dimensions like PR2/Doro, scaled down. Written by hand (see ../README.md). -->
<robot name="tandem_mm">
  <material name="base_grey"><color rgba="0.3 0.32 0.35 1"/></material>
  <material name="dark"><color rgba="0.12 0.12 0.14 1"/></material>
  <material name="white"><color rgba="0.9 0.9 0.88 1"/></material>
  <material name="blue"><color rgba="0.15 0.35 0.7 1"/></material>
  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>
  <material name="silver"><color rgba="0.7 0.72 0.75 1"/></material>

  <!-- holonomic base as three virtual joints: x, y along world axes, then theta -->
  <link name="world_link">
  </link>
  <joint name="base_x_joint" type="prismatic">
    <parent link="world_link"/><child link="base_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-20" upper="20" effort="500" velocity="1"/>
  </joint>
  <link name="base_x_link">
  </link>
  <joint name="base_y_joint" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-20" upper="20" effort="500" velocity="1"/>
  </joint>
  <link name="base_y_link">
  </link>
  <joint name="base_theta_joint" type="continuous">
    <parent link="base_y_link"/><child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="200" velocity="1.5"/>
  </joint>
  <link name="base_link">
    <visual><origin xyz="0 0 0.14" rpy="0 0 0"/><geometry><box size="0.6 0.6 0.22"/></geometry><material name="base_grey"/></visual>
    <collision><origin xyz="0 0 0.14" rpy="0 0 0"/><geometry><box size="0.6 0.6 0.22"/></geometry></collision>
    <visual><origin xyz="0.22 0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.22 0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
    <visual><origin xyz="0.22 -0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.22 -0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
    <visual><origin xyz="-0.22 0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="-0.22 0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
    <visual><origin xyz="-0.22 -0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="-0.22 -0.27 0.05" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
    <inertial><origin xyz="0 0 0.14"/><mass value="60"/><inertia ixx="2.042e+00" ixy="0" ixz="0" iyy="2.042e+00" iyz="0" izz="3.600e+00"/></inertial>
  </link>

  <!-- torso: a column rising out of the base, 0..0.30 m -->
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/><child link="torso_lift_link"/>
    <origin xyz="-0.12 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" effort="1000" velocity="0.05"/>
  </joint>
  <link name="torso_lift_link">
    <visual><origin xyz="0 0 0.4" rpy="0 0 0"/><geometry><box size="0.22 0.3 0.8"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.4" rpy="0 0 0"/><geometry><box size="0.22 0.3 0.8"/></geometry></collision>
    <visual><origin xyz="0.09 0 0.56" rpy="0 0 0"/><geometry><box size="0.16 0.34 0.08"/></geometry><material name="base_grey"/></visual>
    <collision><origin xyz="0.09 0 0.56" rpy="0 0 0"/><geometry><box size="0.16 0.34 0.08"/></geometry></collision>
    <inertial><origin xyz="0 0 0.4"/><mass value="15"/><inertia ixx="9.125e-01" ixy="0" ixz="0" iyy="8.605e-01" iyz="0" izz="1.730e-01"/></inertial>
  </link>

  <!-- pan-tilt head; at zero lift and tilt the camera is 1.35 m above the floor -->
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="head_pan_link"/>
    <origin xyz="0.02 0 0.8" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" effort="6" velocity="3"/>
  </joint>
  <link name="head_pan_link">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.2"/></geometry></collision>
    <inertial><origin xyz="0 0 0.1"/><mass value="0.8"/><inertia ixx="2.987e-03" ixy="0" ixz="0" iyy="2.987e-03" iyz="0" izz="6.400e-04"/></inertial>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/><child link="head_tilt_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.3" effort="6" velocity="3"/>
  </joint>
  <link name="head_tilt_link">
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.14 0.2 0.1"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><box size="0.14 0.2 0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.02"/><mass value="1.2"/><inertia ixx="5.000e-03" ixy="0" ixz="0" iyy="2.960e-03" iyz="0" izz="5.960e-03"/></inertial>
  </link>
  <joint name="head_sensor_joint" type="fixed">
    <parent link="head_tilt_link"/><child link="head_sensor_link"/>
    <origin xyz="0.04 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="head_sensor_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://tandem_mm/meshes/rgbd_sensor.obj"/></geometry><material name="dark"/></visual>
    <collision><geometry><box size="0.06 0.28 0.04"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="2.667e-03" ixy="0" ixz="0" iyy="1.733e-04" iyz="0" izz="2.733e-03"/></inertial>
  </link>

  <!-- the RGB camera sits 25 mm left of the sensor center, behind its front face -->
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_sensor_link"/><child link="head_camera_link"/>
    <origin xyz="0.03 0.025 0" rpy="0 0 0"/>
  </joint>
  <link name="head_camera_link">
  </link>

  <!-- optical frame: z forward, x right, y down (REP 103), from the x-forward camera link -->
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera_link"/><child link="head_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 -1.570796327"/>
  </joint>
  <link name="head_camera_optical_frame">
  </link>

  <!-- 7-DOF arm: 0.10 shoulder offset + 0.32 upper arm + 0.28 forearm, then F/T sensor and gripper -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="shoulder_pan_link"/>
    <origin xyz="0.13 -0.12 0.56" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="2.2" effort="60" velocity="2"/>
  </joint>
  <link name="shoulder_pan_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.16"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="4"/><inertia ixx="1.276e-02" ixy="0" ixz="0" iyy="1.276e-02" iyz="0" izz="8.450e-03"/></inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_pan_link"/><child link="shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.4" effort="60" velocity="2"/>
  </joint>
  <link name="shoulder_lift_link">
    <visual><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="3"/><inertia ixx="7.600e-03" ixy="0" ixz="0" iyy="5.400e-03" iyz="0" izz="7.600e-03"/></inertial>
  </link>
  <joint name="shoulder_roll_joint" type="revolute">
    <parent link="shoulder_lift_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="3"/>
  </joint>
  <link name="upper_arm_link">
    <visual><origin xyz="0.16 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.05" length="0.26"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0.16 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.05" length="0.26"/></geometry></collision>
    <inertial><origin xyz="0.16 0 0"/><mass value="2.5"/><inertia ixx="3.125e-03" ixy="0" ixz="0" iyy="1.565e-02" iyz="0" izz="1.565e-02"/></inertial>
  </link>
  <joint name="elbow_flex_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="elbow_flex_link"/>
    <origin xyz="0.32 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0" effort="30" velocity="3"/>
  </joint>
  <link name="elbow_flex_link">
    <visual><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.05" length="0.11"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="1.633e-03" ixy="0" ixz="0" iyy="1.250e-03" iyz="0" izz="1.633e-03"/></inertial>
  </link>
  <joint name="forearm_roll_joint" type="revolute">
    <parent link="elbow_flex_link"/><child link="forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="15" velocity="3.5"/>
  </joint>
  <link name="forearm_link">
    <visual><origin xyz="0.14 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0.14 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.04" length="0.22"/></geometry></collision>
    <inertial><origin xyz="0.14 0 0"/><mass value="1.5"/><inertia ixx="1.200e-03" ixy="0" ixz="0" iyy="6.650e-03" iyz="0" izz="6.650e-03"/></inertial>
  </link>
  <joint name="wrist_flex_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_flex_link"/>
    <origin xyz="0.28 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="3.5"/>
  </joint>
  <link name="wrist_flex_link">
    <visual><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.035" length="0.08"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796327 0 0"/><geometry><cylinder radius="0.035" length="0.08"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="4.198e-04" ixy="0" ixz="0" iyy="3.063e-04" iyz="0" izz="4.198e-04"/></inertial>
  </link>
  <joint name="wrist_roll_joint" type="continuous">
    <parent link="wrist_flex_link"/><child link="wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="4"/>
  </joint>
  <link name="wrist_roll_link">
    <visual><origin xyz="0.015 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.04" length="0.03"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0.015 0 0" rpy="0 1.570796327 0"/><geometry><cylinder radius="0.04" length="0.03"/></geometry></collision>
    <inertial><origin xyz="0.015 0 0"/><mass value="0.4"/><inertia ixx="3.200e-04" ixy="0" ixz="0" iyy="1.900e-04" iyz="0" izz="1.900e-04"/></inertial>
  </link>

  <!-- wrist force-torque frame at the sensor's tool flange, then a parallel gripper (0..0.09 m opening) -->
  <joint name="wrist_ft_joint" type="fixed">
    <parent link="wrist_roll_link"/><child link="wrist_ft_frame"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
  </joint>
  <link name="wrist_ft_frame">
  </link>
  <joint name="gripper_palm_joint" type="fixed">
    <parent link="wrist_ft_frame"/><child link="gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_palm_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://tandem_mm/meshes/gripper_palm.stl" scale="0.001 0.001 0.001"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.025 0 0"/><geometry><box size="0.05 0.09 0.044"/></geometry></collision>
    <inertial><origin xyz="0.025 0 0"/><mass value="0.6"/><inertia ixx="5.018e-04" ixy="0" ixz="0" iyy="2.218e-04" iyz="0" izz="5.300e-04"/></inertial>
  </link>
  <joint name="gripper_left_finger_joint" type="prismatic">
    <parent link="gripper_palm_link"/><child link="gripper_left_finger_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" effort="40" velocity="0.1"/>
  </joint>
  <link name="gripper_left_finger_link">
    <visual><origin xyz="0.0275 0.006 0" rpy="0 0 0"/><geometry><box size="0.055 0.012 0.024"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0.0275 0.006 0" rpy="0 0 0"/><geometry><box size="0.055 0.012 0.024"/></geometry></collision>
    <inertial><origin xyz="0.0275 0.006 0"/><mass value="0.08"/><inertia ixx="4.800e-06" ixy="0" ixz="0" iyy="2.401e-05" iyz="0" izz="2.113e-05"/></inertial>
  </link>
  <joint name="gripper_right_finger_joint" type="prismatic">
    <parent link="gripper_palm_link"/><child link="gripper_right_finger_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" effort="40" velocity="0.1"/>
    <mimic joint="gripper_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="gripper_right_finger_link">
    <visual><origin xyz="0.0275 -0.006 0" rpy="0 0 0"/><geometry><box size="0.055 0.012 0.024"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0.0275 -0.006 0" rpy="0 0 0"/><geometry><box size="0.055 0.012 0.024"/></geometry></collision>
    <inertial><origin xyz="0.0275 -0.006 0"/><mass value="0.08"/><inertia ixx="4.800e-06" ixy="0" ixz="0" iyy="2.401e-05" iyz="0" izz="2.113e-05"/></inertial>
  </link>

  <!-- tool frame: center between the finger pads, 5 mm inside the fingertips; x out of the gripper -->
  <joint name="gripper_tool_joint" type="fixed">
    <parent link="gripper_palm_link"/><child link="gripper_tool_frame"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_tool_frame">
  </link>
</robot>
