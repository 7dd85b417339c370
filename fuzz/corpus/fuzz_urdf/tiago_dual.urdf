<?xml version="1.0"?>
<!-- PAL TIAGo++ (tiago_dual) kinematics for actpermoma, written from the public numbers in
     shared/reference/tiago-dual.md (PAL tiago_dual_robot / pmb2 / pal_gripper descriptions).
     Only what the project uses: kinematic tree, joint limits, camera mount, and simple
     collision shapes (boxes and cylinders) approximating the body, head and gripper (our own
     estimates, not PAL's meshes; arm links are capsules made in code, see arm_collision.hpp).
     rpy is URDF fixed-axis roll-pitch-yaw. -->
<robot name="tiago_dual">
  <link name="base_footprint"/>
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.0515" rpy="0 0 0"/>
      <geometry><cylinder radius="0.27" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="torso_fixed_link">
    <collision>
      <origin xyz="-0.03 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.22 0.2 0.6"/></geometry>
    </collision>
  </link>
  <link name="torso_lift_link">
    <collision>
      <origin xyz="-0.01 0 -0.12" rpy="0 0 0"/>
      <geometry><box size="0.24 0.26 0.3"/></geometry>
    </collision>
  </link>
  <link name="head_1_link"/>
  <link name="head_2_link">
    <collision>
      <origin xyz="0.02 0.03 0.0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.2 0.22"/></geometry>
    </collision>
  </link>
  <link name="xtion_link"/>
  <link name="xtion_rgb_frame"/>
  <link name="xtion_rgb_optical_frame"/>
  <link name="arm_left_1_link"/>
  <link name="arm_left_2_link"/>
  <link name="arm_left_3_link"/>
  <link name="arm_left_4_link"/>
  <link name="arm_left_5_link"/>
  <link name="arm_left_6_link"/>
  <link name="arm_left_7_link"/>
  <link name="arm_left_tool_link"/>
  <link name="wrist_left_ft_link"/>
  <link name="wrist_left_ft_tool_link"/>
  <link name="gripper_left_link">
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.104 0.078 0.116"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.165" rpy="0 0 0"/>
      <geometry><box size="0.09 0.05 0.11"/></geometry>
    </collision>
  </link>
  <link name="gripper_left_grasping_frame"/>
  <link name="arm_right_1_link"/>
  <link name="arm_right_2_link"/>
  <link name="arm_right_3_link"/>
  <link name="arm_right_4_link"/>
  <link name="arm_right_5_link"/>
  <link name="arm_right_6_link"/>
  <link name="arm_right_7_link"/>
  <link name="arm_right_tool_link"/>
  <link name="wrist_right_ft_link"/>
  <link name="wrist_right_ft_tool_link"/>
  <link name="gripper_right_link">
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.104 0.078 0.116"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.165" rpy="0 0 0"/>
      <geometry><box size="0.09 0.05 0.11"/></geometry>
    </collision>
  </link>
  <link name="gripper_right_grasping_frame"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0985" rpy="0 0 0"/>
  </joint>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso_fixed_link"/>
    <origin xyz="-0.062 0 0.193" rpy="0 0 0"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="torso_fixed_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="0 0 0.597" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.35" velocity="0.07" effort="2000"/>
  </joint>
  <joint name="head_1_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="head_1_link"/>
    <origin xyz="0.182 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.309" upper="1.309" velocity="3.0" effort="10"/>
  </joint>
  <joint name="head_2_joint" type="revolute">
    <parent link="head_1_link"/>
    <child link="head_2_link"/>
    <origin xyz="0.005 0 0.098" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0472" upper="0.7854" velocity="3.0" effort="10"/>
  </joint>
  <joint name="xtion_joint" type="fixed">
    <parent link="head_2_link"/>
    <child link="xtion_link"/>
    <origin xyz="0.0908 0.08 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <joint name="xtion_rgb_joint" type="fixed">
    <parent link="xtion_link"/>
    <child link="xtion_rgb_frame"/>
    <origin xyz="0 0.022 0" rpy="0 0 0"/>
  </joint>
  <joint name="xtion_rgb_optical_joint" type="fixed">
    <parent link="xtion_rgb_frame"/>
    <child link="xtion_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <joint name="arm_left_1_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="arm_left_1_link"/>
    <origin xyz="0.02556 0.19 -0.171" rpy="3.141592653589793 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1781" upper="1.5708" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_left_2_joint" type="revolute">
    <parent link="arm_left_1_link"/>
    <child link="arm_left_2_link"/>
    <origin xyz="0.125 -0.0195 0.031" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1781" upper="1.5708" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_left_3_joint" type="revolute">
    <parent link="arm_left_2_link"/>
    <child link="arm_left_3_link"/>
    <origin xyz="0.0895 0 -0.0015" rpy="-1.5707963267948966 3.141592653589793 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="3.927" velocity="2.35" effort="40"/>
  </joint>
  <joint name="arm_left_4_joint" type="revolute">
    <parent link="arm_left_3_link"/>
    <child link="arm_left_4_link"/>
    <origin xyz="-0.02 -0.027 0.222" rpy="1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3927" upper="2.3562" velocity="2.35" effort="40"/>
  </joint>
  <joint name="arm_left_5_joint" type="revolute">
    <parent link="arm_left_4_link"/>
    <child link="arm_left_5_link"/>
    <origin xyz="0.162 -0.02 -0.027" rpy="1.5707963267948966 -1.5707963267948966 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_left_6_joint" type="revolute">
    <parent link="arm_left_5_link"/>
    <child link="arm_left_6_link"/>
    <origin xyz="0 0 -0.15" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4137" upper="1.4137" velocity="1.76" effort="40"/>
  </joint>
  <joint name="arm_left_7_joint" type="revolute">
    <parent link="arm_left_6_link"/>
    <child link="arm_left_7_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.76" effort="40"/>
  </joint>
  <joint name="arm_left_tool_joint" type="fixed">
    <parent link="arm_left_7_link"/>
    <child link="arm_left_tool_link"/>
    <origin xyz="0 0 -0.046" rpy="1.5707963267948966 1.5707963267948966 3.141592653589793"/>
  </joint>
  <joint name="wrist_left_ft_joint" type="fixed">
    <parent link="arm_left_tool_link"/>
    <child link="wrist_left_ft_link"/>
    <origin xyz="0.00785 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>
  <joint name="wrist_left_tool_joint" type="fixed">
    <parent link="wrist_left_ft_link"/>
    <child link="wrist_left_ft_tool_link"/>
    <origin xyz="0 0 0.012725" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
  </joint>
  <joint name="gripper_left_joint" type="fixed">
    <parent link="wrist_left_ft_tool_link"/>
    <child link="gripper_left_link"/>
    <origin xyz="0.01 0 0" rpy="1.5707963267948966 1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="gripper_left_grasping_frame_joint" type="fixed">
    <parent link="gripper_left_link"/>
    <child link="gripper_left_grasping_frame"/>
    <origin xyz="0 0 -0.12" rpy="-1.5708 1.5708 0"/>
  </joint>
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="arm_right_1_link"/>
    <origin xyz="0.02556 -0.19 -0.171" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1781" upper="1.5708" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_right_2_joint" type="revolute">
    <parent link="arm_right_1_link"/>
    <child link="arm_right_2_link"/>
    <origin xyz="0.125 -0.0195 -0.031" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.1781" upper="1.5708" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_right_3_joint" type="revolute">
    <parent link="arm_right_2_link"/>
    <child link="arm_right_3_link"/>
    <origin xyz="0.0895 0 -0.0015" rpy="-1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="3.927" velocity="2.35" effort="40"/>
  </joint>
  <joint name="arm_right_4_joint" type="revolute">
    <parent link="arm_right_3_link"/>
    <child link="arm_right_4_link"/>
    <origin xyz="-0.02 -0.027 -0.222" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3927" upper="2.3562" velocity="2.35" effort="40"/>
  </joint>
  <joint name="arm_right_5_joint" type="revolute">
    <parent link="arm_right_4_link"/>
    <child link="arm_right_5_link"/>
    <origin xyz="-0.162 0.02 0.027" rpy="1.5707963267948966 -1.5707963267948966 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.95" effort="40"/>
  </joint>
  <joint name="arm_right_6_joint" type="revolute">
    <parent link="arm_right_5_link"/>
    <child link="arm_right_6_link"/>
    <origin xyz="0 0 0.15" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4137" upper="1.4137" velocity="1.76" effort="40"/>
  </joint>
  <joint name="arm_right_7_joint" type="revolute">
    <parent link="arm_right_6_link"/>
    <child link="arm_right_7_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.76" effort="40"/>
  </joint>
  <joint name="arm_right_tool_joint" type="fixed">
    <parent link="arm_right_7_link"/>
    <child link="arm_right_tool_link"/>
    <origin xyz="0 0 0.046" rpy="1.5707963267948966 -1.5707963267948966 3.141592653589793"/>
  </joint>
  <joint name="wrist_right_ft_joint" type="fixed">
    <parent link="arm_right_tool_link"/>
    <child link="wrist_right_ft_link"/>
    <origin xyz="0.00785 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>
  <joint name="wrist_right_tool_joint" type="fixed">
    <parent link="wrist_right_ft_link"/>
    <child link="wrist_right_ft_tool_link"/>
    <origin xyz="0 0 0.012725" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
  </joint>
  <joint name="gripper_right_joint" type="fixed">
    <parent link="wrist_right_ft_tool_link"/>
    <child link="gripper_right_link"/>
    <origin xyz="0.01 0 0" rpy="1.5707963267948966 1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="gripper_right_grasping_frame_joint" type="fixed">
    <parent link="gripper_right_link"/>
    <child link="gripper_right_grasping_frame"/>
    <origin xyz="0 0 -0.12" rpy="-1.5708 1.5708 0"/>
  </joint>
</robot>
