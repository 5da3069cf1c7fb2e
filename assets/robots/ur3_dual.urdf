<?xml version="1.0"?>
<!--
  Dual-arm UR3 ("UR3D", Wan et al.) with Robotiq 2F-85-like grippers, for tetherplan.
  World: x forward, z up. Collision geometry only approximates the real links with
  primitives. Each arm follows the standard UR3 DH table: the origin of joint i+1 in link i
  is Tz(d_i) Tx(a_i) Rx(alpha_i) and every joint turns about its local z, so the chain
  <side>_base_link -> <side>_flange equals the textbook DH product.
  Visuals repeat the collision shapes. Link frames: see the comment above each link.
-->
<robot name="ur3_dual">
  <link name="world"/>
  <joint name="torso_joint" type="fixed">
    <parent link="world"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- column from the floor, a shoulder block and the two arm mount plates -->
  <link name="torso">
    <visual>
      <origin xyz="-0.06 0 0.75" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 1.5"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.06 0 1.64" rpy="0 0 0"/>
      <geometry><box size="0.2 0.34 0.28"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0.23728679656440357 1.6317132034355966" rpy="-2.356194490192345 0 0"/>
      <geometry><box size="0.14 0.14 0.06"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 -0.23728679656440357 1.6317132034355966" rpy="-2.356194490192345 0 3.141592653589793"/>
      <geometry><box size="0.14 0.14 0.06"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.06 0 0.75" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 1.5"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.06 0 1.64" rpy="0 0 0"/>
      <geometry><box size="0.2 0.34 0.28"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.23728679656440357 1.6317132034355966" rpy="-2.356194490192345 0 0"/>
      <geometry><box size="0.14 0.14 0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.23728679656440357 1.6317132034355966" rpy="-2.356194490192345 0 3.141592653589793"/>
      <geometry><box size="0.14 0.14 0.06"/></geometry>
    </collision>
  </link>
  <joint name="table_joint" type="fixed">
    <parent link="world"/>
    <child link="table"/>
    <origin xyz="0.45 0 1.082" rpy="0 0 0"/>
  </joint>
  <!-- table top, frame at its centre -->
  <link name="table">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 1.83 0.024"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 1.83 0.024"/></geometry>
    </collision>
  </link>

  <!-- ==================== left arm (UR3, standard DH) ==================== -->
  <joint name="left_base_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_base_link"/>
    <origin xyz="0 0.2585 1.6105" rpy="-2.356194490192345 0 0"/>
  </joint>
  <!-- DH frame 0: z = joint 1 axis -->
  <link name="left_base_link">
    <visual>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.064" length="0.086"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.064" length="0.086"/></geometry>
    </collision>
  </link>
  <!-- after joint 1; joint 2 axis (z1) is -y here, at height d1 -->
  <link name="left_shoulder_link">
    <visual>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.13"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 -0.05 0.1519" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.13"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.05 0.1519" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.145"/></geometry>
    </collision>
  </link>
  <!-- DH frame 1 turned by joint 2: tube along x at the shoulder offset, elbow housing at x = a2 -->
  <link name="left_upper_arm_link">
    <visual>
      <origin xyz="-0.121825 0 0.1198" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.24365"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.24365 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.24365 0 0.0649" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.121825 0 0.1198" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.24365"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.24365 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.24365 0 0.0649" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </collision>
  </link>
  <!-- DH frame 2 turned by joint 3: tube along x to the wrist at x = a3 -->
  <link name="left_forearm_link">
    <visual>
      <origin xyz="-0.106625 0 0.0273" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.038" length="0.21325"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.21325 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.106625 0 0.0273" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.038" length="0.21325"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.21325 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </collision>
  </link>
  <!-- DH frame 3 turned by joint 4: housing along the joint 4 axis up to joint 5 at z = d4 -->
  <link name="left_wrist_1_link">
    <visual>
      <origin xyz="0 0 0.056175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.11235"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.056175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.11235"/></geometry>
    </collision>
  </link>
  <!-- DH frame 4 turned by joint 5: housing along the joint 5 axis up to joint 6 at z = d5 -->
  <link name="left_wrist_2_link">
    <visual>
      <origin xyz="0 0 0.025174999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.12035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.025174999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.12035"/></geometry>
    </collision>
  </link>
  <!-- DH frame 5 turned by joint 6: housing along the joint 6 axis up to the flange at z = d6 -->
  <link name="left_wrist_3_link">
    <visual>
      <origin xyz="0 0 0.02345" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.1169"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02345" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.1169"/></geometry>
    </collision>
  </link>
  <joint name="left_shoulder_pan_joint" type="revolute">
    <parent link="left_base_link"/>
    <child link="left_shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="left_shoulder_lift_joint" type="revolute">
    <parent link="left_shoulder_link"/>
    <child link="left_upper_arm_link"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="left_elbow_joint" type="revolute">
    <parent link="left_upper_arm_link"/>
    <child link="left_forearm_link"/>
    <origin xyz="-0.24365 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="left_wrist_1_joint" type="revolute">
    <parent link="left_forearm_link"/>
    <child link="left_wrist_1_link"/>
    <origin xyz="-0.21325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="left_wrist_2_joint" type="revolute">
    <parent link="left_wrist_1_link"/>
    <child link="left_wrist_2_link"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="left_wrist_3_joint" type="revolute">
    <parent link="left_wrist_2_link"/>
    <child link="left_wrist_3_link"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="left_flange_joint" type="fixed">
    <parent link="left_wrist_3_link"/>
    <child link="left_flange"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 6 (tool0); coupling of 0.0484 m to the gripper -->
  <link name="left_flange">
    <visual>
      <origin xyz="0 0 0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0504"/></geometry>
    </collision>
  </link>
  <joint name="left_gripper_joint" type="fixed">
    <parent link="left_flange"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.0484" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- Robotiq 2F-85-like body, frame on its mounting face; fingers close along x -->
  <link name="left_gripper_base">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.06"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.08 0.055 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.08 0.055 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_a_joint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_finger_a"/>
    <origin xyz="0.052500000000000005 0 0.1325" rpy="0 0 0"/>
  </joint>
  <link name="left_finger_a">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_b_joint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_finger_b"/>
    <origin xyz="-0.052500000000000005 0 0.1325" rpy="0 0 0"/>
  </joint>
  <link name="left_finger_b">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </collision>
  </link>
  <joint name="left_tcp_joint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <!-- grasp centre: z = approach direction, x = finger closing direction -->
  <link name="left_tcp"/>

  <!-- ==================== right arm (UR3, standard DH) ==================== -->
  <joint name="right_base_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_base_link"/>
    <origin xyz="0 -0.2585 1.6105" rpy="-2.356194490192345 0 3.141592653589793"/>
  </joint>
  <!-- DH frame 0: z = joint 1 axis -->
  <link name="right_base_link">
    <visual>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.064" length="0.086"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <geometry><cylinder radius="0.064" length="0.086"/></geometry>
    </collision>
  </link>
  <!-- after joint 1; joint 2 axis (z1) is -y here, at height d1 -->
  <link name="right_shoulder_link">
    <visual>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.13"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 -0.05 0.1519" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.13"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.05 0.1519" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0455" length="0.145"/></geometry>
    </collision>
  </link>
  <!-- DH frame 1 turned by joint 2: tube along x at the shoulder offset, elbow housing at x = a2 -->
  <link name="right_upper_arm_link">
    <visual>
      <origin xyz="-0.121825 0 0.1198" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.24365"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.24365 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.24365 0 0.0649" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.121825 0 0.1198" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.24365"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.24365 0 0.1198" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.24365 0 0.0649" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.11"/></geometry>
    </collision>
  </link>
  <!-- DH frame 2 turned by joint 3: tube along x to the wrist at x = a3 -->
  <link name="right_forearm_link">
    <visual>
      <origin xyz="-0.106625 0 0.0273" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.038" length="0.21325"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </visual>
    <visual>
      <origin xyz="-0.21325 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.106625 0 0.0273" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.038" length="0.21325"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.21325 0 0.0273" rpy="0 0 0"/>
      <geometry><sphere radius="0.038"/></geometry>
    </collision>
  </link>
  <!-- DH frame 3 turned by joint 4: housing along the joint 4 axis up to joint 5 at z = d4 -->
  <link name="right_wrist_1_link">
    <visual>
      <origin xyz="0 0 0.056175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.11235"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.056175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.11235"/></geometry>
    </collision>
  </link>
  <!-- DH frame 4 turned by joint 5: housing along the joint 5 axis up to joint 6 at z = d5 -->
  <link name="right_wrist_2_link">
    <visual>
      <origin xyz="0 0 0.025174999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.12035"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.025174999999999996" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.12035"/></geometry>
    </collision>
  </link>
  <!-- DH frame 5 turned by joint 6: housing along the joint 6 axis up to the flange at z = d6 -->
  <link name="right_wrist_3_link">
    <visual>
      <origin xyz="0 0 0.02345" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.1169"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.02345" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.1169"/></geometry>
    </collision>
  </link>
  <joint name="right_shoulder_pan_joint" type="revolute">
    <parent link="right_base_link"/>
    <child link="right_shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="right_shoulder_lift_joint" type="revolute">
    <parent link="right_shoulder_link"/>
    <child link="right_upper_arm_link"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="56"/>
  </joint>
  <joint name="right_elbow_joint" type="revolute">
    <parent link="right_upper_arm_link"/>
    <child link="right_forearm_link"/>
    <origin xyz="-0.24365 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="right_wrist_1_joint" type="revolute">
    <parent link="right_forearm_link"/>
    <child link="right_wrist_1_link"/>
    <origin xyz="-0.21325 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="right_wrist_2_joint" type="revolute">
    <parent link="right_wrist_1_link"/>
    <child link="right_wrist_2_link"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="right_wrist_3_joint" type="revolute">
    <parent link="right_wrist_2_link"/>
    <child link="right_wrist_3_link"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="6.283185307179586" effort="12"/>
  </joint>
  <joint name="right_flange_joint" type="fixed">
    <parent link="right_wrist_3_link"/>
    <child link="right_flange"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <!-- DH frame 6 (tool0); coupling of 0.0484 m to the gripper -->
  <link name="right_flange">
    <visual>
      <origin xyz="0 0 0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.0504"/></geometry>
    </collision>
  </link>
  <joint name="right_gripper_joint" type="fixed">
    <parent link="right_flange"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.0484" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- Robotiq 2F-85-like body, frame on its mounting face; fingers close along x -->
  <link name="right_gripper_base">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.06"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.08 0.055 0.05"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.06"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.08 0.055 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_finger_a_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_finger_a"/>
    <origin xyz="0.052500000000000005 0 0.1325" rpy="0 0 0"/>
  </joint>
  <link name="right_finger_a">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </collision>
  </link>
  <joint name="right_finger_b_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_finger_b"/>
    <origin xyz="-0.052500000000000005 0 0.1325" rpy="0 0 0"/>
  </joint>
  <link name="right_finger_b">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.045"/></geometry>
    </collision>
  </link>
  <joint name="right_tcp_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_tcp"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
  </joint>
  <!-- grasp centre: z = approach direction, x = finger closing direction -->
  <link name="right_tcp"/>
</robot>
