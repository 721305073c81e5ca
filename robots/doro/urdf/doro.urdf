<?xml version="1.0"?>
<!-- Doro-like domestic robot (paper 002): holonomic base, body column, pan-tilt head with an
     Xtion-like RGB-D camera, and a Kinova Jaco 6-DOF arm (j2s6s200) on the front right of the
     body. The arm's kinematics, inertias and meshes are the real Jaco's, from
     ../shared/data/robots-example-robot-data (kinova_description, BSD; its meshes referenced as
     package://example-robot-data/...). The shipped Jaco URDF has its two fingers fixed, so the
     hand here is the Jaco hand mesh with two prismatic finger pads (our parallel-gripper
     convention: gripper_left/right_finger_joint, gripper_tool_frame). Written by hand; see
     ../../README.md. -->
<robot name="doro">
  <material name="doro_white"><color rgba="0.92 0.92 0.9 1"/></material>
  <material name="doro_grey"><color rgba="0.32 0.34 0.37 1"/></material>
  <material name="doro_dark"><color rgba="0.12 0.12 0.14 1"/></material>
  <material name="doro_blue"><color rgba="0.2 0.4 0.72 1"/></material>
  <material name="carbon_fiber"><color rgba="0.3 0.3 0.3 1"/></material>
  <material name="silver"><color rgba="0.7 0.72 0.75 1"/></material>

  <!-- holonomic base as three virtual joints: x, y along world axes, then theta -->
  <link name="world_link"/>
  <joint name="base_x_joint" type="prismatic">
    <parent link="world_link"/><child link="base_x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-20" upper="20" effort="500" velocity="0.8"/>
  </joint>
  <link name="base_x_link"/>
  <joint name="base_y_joint" type="prismatic">
    <parent link="base_x_link"/><child link="base_y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-20" upper="20" effort="500" velocity="0.8"/>
  </joint>
  <link name="base_y_link"/>
  <joint name="base_theta_joint" type="continuous">
    <parent link="base_y_link"/><child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="200" velocity="1.2"/>
  </joint>
  <link name="base_link">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><box size="0.56 0.56 0.22"/></geometry><material name="doro_grey"/></visual>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><box size="0.56 0.56 0.22"/></geometry></collision>
    <visual><origin xyz="0.2 0.2 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.06"/></geometry><material name="doro_dark"/></visual>
    <visual><origin xyz="0.2 -0.2 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.06"/></geometry><material name="doro_dark"/></visual>
    <visual><origin xyz="-0.2 0.2 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.06"/></geometry><material name="doro_dark"/></visual>
    <visual><origin xyz="-0.2 -0.2 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.06"/></geometry><material name="doro_dark"/></visual>
    <inertial><origin xyz="0 0 0.15"/><mass value="60"/><inertia ixx="1.810e+00" ixy="0" ixz="0" iyy="1.810e+00" iyz="0" izz="3.136e+00"/></inertial>
  </link>

  <!-- body column, a tray-like shoulder in front, the arm's mount on its right -->
  <joint name="body_joint" type="fixed">
    <parent link="base_link"/><child link="body_link"/>
    <origin xyz="-0.1 0 0.26" rpy="0 0 0"/>
  </joint>
  <link name="body_link">
    <visual><origin xyz="0 0 0.45" rpy="0 0 0"/><geometry><box size="0.26 0.34 0.9"/></geometry><material name="doro_white"/></visual>
    <collision><origin xyz="0 0 0.45" rpy="0 0 0"/><geometry><box size="0.26 0.34 0.9"/></geometry></collision>
    <inertial><origin xyz="0 0 0.45"/><mass value="20"/><inertia ixx="1.543e+00" ixy="0" ixz="0" iyy="1.463e+00" iyz="0" izz="3.053e-01"/></inertial>
  </link>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="body_link"/><child link="arm_mount_link"/>
    <origin xyz="0.2 -0.14 0.5" rpy="0 0 0"/>
  </joint>
  <link name="arm_mount_link">
    <visual><origin xyz="-0.04 0 -0.03" rpy="0 0 0"/><geometry><box size="0.16 0.12 0.06"/></geometry><material name="doro_grey"/></visual>
    <collision><origin xyz="-0.04 0 -0.03" rpy="0 0 0"/><geometry><box size="0.16 0.12 0.06"/></geometry></collision>
    <inertial><origin xyz="-0.04 0 -0.03"/><mass value="1"/><inertia ixx="1.500e-03" ixy="0" ixz="0" iyy="2.433e-03" iyz="0" izz="3.333e-03"/></inertial>
  </link>

  <!-- head: pan, tilt (positive tilts down), the RGB-D housing and its frames -->
  <joint name="head_pan_joint" type="revolute">
    <parent link="body_link"/><child link="head_pan_link"/>
    <origin xyz="0.03 0 0.9" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="6" velocity="2.5"/>
  </joint>
  <link name="head_pan_link">
    <visual><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry><material name="doro_dark"/></visual>
    <collision><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0.08"/><mass value="0.8"/><inertia ixx="2.027e-03" ixy="0" ixz="0" iyy="2.027e-03" iyz="0" izz="6.400e-04"/></inertial>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/><child link="head_tilt_link"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4" upper="1.2" effort="6" velocity="2.5"/>
  </joint>
  <link name="head_tilt_link">
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.16 0.24 0.12"/></geometry><material name="doro_white"/></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.16 0.24 0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.03"/><mass value="1.4"/><inertia ixx="8.400e-03" ixy="0" ixz="0" iyy="4.667e-03" iyz="0" izz="9.707e-03"/></inertial>
  </link>
  <joint name="head_sensor_joint" type="fixed">
    <parent link="head_tilt_link"/><child link="head_sensor_link"/>
    <origin xyz="0.05 0 0.11" rpy="0 0 0"/>
  </joint>
  <link name="head_sensor_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="package://tandem_mm/meshes/rgbd_sensor.obj"/></geometry><material name="doro_dark"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.18 0.04"/></geometry></collision>
    <inertial><origin xyz="0 0 0"/><mass value="0.25"/><inertia ixx="7.083e-04" ixy="0" ixz="0" iyy="8.542e-05" iyz="0" izz="7.271e-04"/></inertial>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_sensor_link"/><child link="head_camera_link"/>
    <origin xyz="0.03 0.025 0" rpy="0 0 0"/>
  </joint>
  <link name="head_camera_link"/>
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera_link"/><child link="head_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 -1.570796327"/>
  </joint>
  <link name="head_camera_optical_frame"/>

  <!-- Kinova Jaco j2s6s200 (kinematics, inertias and meshes from kinova_description) -->
  <joint name="jaco_mount_joint" type="fixed">
    <parent link="arm_mount_link"/><child link="j2s6s200_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 1.57079632679"/>
  </joint>
  <link name="j2s6s200_link_base">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/base.dae"/></geometry><material name="carbon_fiber"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/base.dae"/></geometry></collision>
    <inertial><mass value="0.46784"/><origin rpy="0 0 0" xyz="0 0 0.1255"/><inertia ixx="0.000951270861568" ixy="0" ixz="0" iyy="0.000951270861568" iyz="0" izz="0.000374272"/></inertial>
  </link>
  <joint name="j2s6s200_joint_1" type="continuous">
    <parent link="j2s6s200_link_base"/><child link="j2s6s200_link_1"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" lower="-6.28318530718" upper="6.28318530718" velocity="0.628318530718"/>
    <origin rpy="0 3.14159265359 0" xyz="0 0 0.15675"/>
  </joint>
  <link name="j2s6s200_link_1">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/shoulder.dae"/></geometry><material name="carbon_fiber"/></visual>
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/></geometry><material name="silver"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/shoulder.dae"/></geometry></collision>
    <inertial><mass value="0.7477"/><origin xyz="0 -0.002 -0.0605"/><inertia ixx="0.00152031725204" ixy="0" ixz="0" iyy="0.00152031725204" iyz="0" izz="0.00059816"/></inertial>
  </link>
  <joint name="j2s6s200_joint_2" type="revolute">
    <parent link="j2s6s200_link_1"/><child link="j2s6s200_link_2"/>
    <axis xyz="0 0 1"/>
    <limit effort="80" lower="0.820304748437" upper="5.46288055874" velocity="0.628318530718"/>
    <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.0016 -0.11875"/>
  </joint>
  <link name="j2s6s200_link_2">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/arm.dae"/></geometry><material name="carbon_fiber"/></visual>
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/></geometry><material name="silver"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/arm.dae"/></geometry></collision>
    <inertial><mass value="0.99"/><origin xyz="0 -0.2065 -0.01"/><inertia ixx="0.010502207991" ixy="0" ixz="0" iyy="0.000792" iyz="0" izz="0.010502207991"/></inertial>
  </link>
  <joint name="j2s6s200_joint_3" type="revolute">
    <parent link="j2s6s200_link_2"/><child link="j2s6s200_link_3"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" lower="0.331612557879" upper="5.9515727493" velocity="0.628318530718"/>
    <origin rpy="0 3.14159265359 0" xyz="0 -0.410 0"/>
  </joint>
  <link name="j2s6s200_link_3">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/forearm.dae"/></geometry><material name="carbon_fiber"/></visual>
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_big.dae"/></geometry><material name="silver"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/forearm.dae"/></geometry></collision>
    <inertial><mass value="0.6763"/><origin xyz="0 0.081 -0.0086"/><inertia ixx="0.00142022431908" ixy="0" ixz="0" iyy="0.000304335" iyz="0" izz="0.00142022431908"/></inertial>
  </link>
  <joint name="j2s6s200_joint_4" type="continuous">
    <parent link="j2s6s200_link_3"/><child link="j2s6s200_link_4"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" lower="-6.28318530718" upper="6.28318530718" velocity="0.837758040957"/>
    <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.2073 -0.0114"/>
  </joint>
  <link name="j2s6s200_link_4">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_1.dae"/></geometry><material name="carbon_fiber"/></visual>
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/></geometry><material name="silver"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_1.dae"/></geometry></collision>
    <inertial><mass value="0.463"/><origin xyz="0 0.0028848942 -0.0541932613"/><inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="0.0004321316048" iyz="0" izz="9.26e-05"/></inertial>
  </link>
  <joint name="j2s6s200_joint_5" type="revolute">
    <parent link="j2s6s200_link_4"/><child link="j2s6s200_link_5"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" lower="0.523598775598" upper="5.75958653158" velocity="0.837758040957"/>
    <origin rpy="1.57079632679 0 3.14159265359" xyz="0 0 -0.10375"/>
  </joint>
  <link name="j2s6s200_link_5">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_2.dae"/></geometry><material name="carbon_fiber"/></visual>
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/></geometry><material name="silver"/></visual>
    <collision><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/wrist_spherical_2.dae"/></geometry></collision>
    <inertial><mass value="0.463"/><origin xyz="0 0.0497208855 -0.0028562765"/><inertia ixx="0.0004321316048" ixy="0" ixz="0" iyy="9.26e-05" iyz="0" izz="0.0004321316048"/></inertial>
  </link>
  <joint name="j2s6s200_joint_6" type="continuous">
    <parent link="j2s6s200_link_5"/><child link="j2s6s200_link_6"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" lower="-6.28318530718" upper="6.28318530718" velocity="0.837758040957"/>
    <origin rpy="-1.57079632679 0 3.14159265359" xyz="0 0.10375 0"/>
  </joint>
  <link name="j2s6s200_link_6">
    <visual><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/ring_small.dae"/></geometry><material name="silver"/></visual>
    <inertial><mass value="0.2"/><origin xyz="0 0 -0.01"/><inertia ixx="1.0e-04" ixy="0" ixz="0" iyy="1.0e-04" iyz="0" izz="1.0e-04"/></inertial>
  </link>

  <!-- The hand. wrist_ft_frame: x out of the hand (the Jaco's -z of link 6), y the fingers'
       closing direction (its y), the wrist force sensor's frame. -->
  <joint name="wrist_ft_joint" type="fixed">
    <parent link="j2s6s200_link_6"/><child link="wrist_ft_frame"/>
    <origin xyz="0 0 0" rpy="0 1.57079632679 0"/>
  </joint>
  <link name="wrist_ft_frame"/>
  <joint name="gripper_palm_joint" type="fixed">
    <parent link="wrist_ft_frame"/><child link="gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_palm_link">
    <visual><origin xyz="0 0 0" rpy="0 -1.57079632679 0"/><geometry><mesh filename="package://example-robot-data/robots/kinova_description/meshes/hand_2finger.dae"/></geometry><material name="carbon_fiber"/></visual>
    <collision><origin xyz="0.06 0 0"/><geometry><box size="0.1 0.09 0.07"/></geometry></collision>
    <inertial><mass value="0.79"/><origin xyz="0.06 0 0"/><inertia ixx="0.0003453236187" ixy="0" ixz="0" iyy="0.0005816" iyz="0" izz="0.0003453236187"/></inertial>
  </link>
  <joint name="gripper_left_finger_joint" type="prismatic">
    <parent link="gripper_palm_link"/><child link="gripper_left_finger_link"/>
    <origin xyz="0.11 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="40" velocity="0.1"/>
  </joint>
  <link name="gripper_left_finger_link">
    <visual><origin xyz="0.03 0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.026"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0.03 0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.026"/></geometry></collision>
    <inertial><origin xyz="0.03 0.007 0"/><mass value="0.05"/><inertia ixx="3.633e-06" ixy="0" ixz="0" iyy="1.782e-05" iyz="0" izz="1.582e-05"/></inertial>
  </link>
  <joint name="gripper_right_finger_joint" type="prismatic">
    <parent link="gripper_palm_link"/><child link="gripper_right_finger_link"/>
    <origin xyz="0.11 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="40" velocity="0.1"/>
    <mimic joint="gripper_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="gripper_right_finger_link">
    <visual><origin xyz="0.03 -0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.026"/></geometry><material name="silver"/></visual>
    <collision><origin xyz="0.03 -0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.026"/></geometry></collision>
    <inertial><origin xyz="0.03 -0.007 0"/><mass value="0.05"/><inertia ixx="3.633e-06" ixy="0" ixz="0" iyy="1.782e-05" iyz="0" izz="1.582e-05"/></inertial>
  </link>
  <!-- tool frame: between the finger pads, 5 mm inside the fingertips (the Jaco's end effector
       point, 0.16 m from the wrist) -->
  <joint name="gripper_tool_joint" type="fixed">
    <parent link="gripper_palm_link"/><child link="gripper_tool_frame"/>
    <origin xyz="0.165 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_tool_frame"/>
</robot>
