<?xml version="1.0" encoding="utf-8"?>
<!--
  stride's model of the MIT Humanoid (Chignoli et al. 2021): floating base + 18 revolute joints,
  5 per leg (hip yaw, hip abad, hip pitch, knee, ankle) and 4 per arm (shoulder pitch, shoulder
  abad, shoulder yaw, elbow), with line feet (toe and heel points).

  Figures (masses, CoM, inertias, joint origins, axes, limits, efforts, velocities) are taken from
  the public pkGym "humanoid_R_ht" URDF of the MIT Biomimetic Robotics Lab. This file is stride's
  own: visual meshes are left out, every numeric attribute is a clean number (urdfdom 3.0 rejects
  values with spaces inside the quotes), and the joints carry no numeric prefixes.

  Joint order: the order of the revolute <joint> elements below IS the actuator order used by
  stride (q, v, torques): right leg, left leg, right arm, left arm.

  Decisions, stated once:
  - Foot Iyy. The reference gives the foot links Iyy = 0.08 kg m^2 with the comment "default
    0.000806, modified to account for reflected motor inertia" (its notes also mention 0.0806 on
    one side). Rotor (reflected motor) inertia is a property of the ankle joint's drive, not of the
    foot link: adding it to the link inertia makes the foot 100x harder to spin about every axis
    through its CoM, including in free flight, and puts a wrong term in the centroidal inertia and
    in the off-diagonal blocks of H. stride therefore uses the CAD value Iyy = 0.000806 on both
    feet. Rotor inertia is not modelled in this file (the plant simulates rigid links; the paper's
    Spatial_V2 model adds it as joint armature, which a later change can add as a joint property).
  - Line feet. The reference places a toe box (0.08 x 0.04 x 0.02 m) centred 0.085 m ahead of the
    ankle axis and a heel box (0.06 x 0.04 x 0.02 m) centred 0.05 m behind it, both 0.03 m below
    it. Their lower faces, the sole, are 0.04 m below the ankle axis. stride's frames
    "<side>_foot" (the paper's contact frame {F}), "<side>_toe" and "<side>_heel" lie ON the sole,
    so that they touch the ground when the foot is flat: {F} is directly below the ankle axis,
    toe at +0.085 m (l_t) and heel at -0.05 m (l_h) along {F}'s x axis. The collision boxes are
    where the reference puts them. The foot body itself is the link "<side>_foot_link".
  - Point masses. The reference gives the toe, heel and hand links 0.001 kg each with a zero
    inertia tensor. stride keeps the masses (the total stays 24.2536 kg) and gives each the inertia
    of a uniform solid of its collision shape (boxes for toe and heel, a 0.025 m sphere for the
    hand), so that every inertia is positive definite. The reference puts the hand's CoM at
    z = -0.27 in the hand frame, which is itself 0.27 m below the elbow (a doubled offset); stride
    puts it at the hand frame's origin.
  - Nominal standing posture (<stride_nominal_posture>, read by stride's loader, ignored by other
    URDF readers): hip pitch -0.4, knee 0.9, ankle -0.5 rad, which keeps the soles level (the
    fixed pitch offsets of the hip-yaw, hip-abad and hip-pitch joint origins cancel).
-->
<robot name="mit_humanoid">

  <!-- ============================== torso ============================== -->
  <link name="base">
    <inertial>
      <origin xyz="0.009598 0.000935 0.151714" rpy="0 0 0"/>
      <mass value="7.954054"/>
      <inertia ixx="0.168459" ixy="0.000124" ixz="0.006493" iyy="0.101358" iyz="0.000278" izz="0.091754"/>
    </inertial>
    <collision>
      <origin xyz="0.023 0 0.08" rpy="0 0 0"/>
      <geometry>
        <box size="0.15 0.3 0.35"/>
      </geometry>
    </collision>
  </link>

  <!-- ============================== right leg ============================== -->
  <joint name="right_hip_yaw" type="revolute">
    <origin xyz="0 -0.082 0" rpy="0 -0.174533 0"/>
    <parent link="base"/>
    <child link="right_hip_yaw"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="right_hip_yaw">
    <inertial>
      <origin xyz="-0.065362 0.000128 -0.063947" rpy="0 0 0"/>
      <mass value="0.842752"/>
      <inertia ixx="0.001502" ixy="-0.000004" ixz="-0.000533" iyy="0.001361" iyz="0" izz="0.001170"/>
    </inertial>
  </link>

  <joint name="right_hip_abad" type="revolute">
    <origin xyz="-0.06435 0 -0.07499" rpy="0 0.436332 0"/>
    <parent link="right_hip_yaw"/>
    <child link="right_hip_abad"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="right_hip_abad">
    <inertial>
      <origin xyz="0.067579 0.013035 0.000132" rpy="0 0 0"/>
      <mass value="1.199631"/>
      <inertia ixx="0.001745" ixy="-0.000003" ixz="0.000082" iyy="0.003338" iyz="-0.000010" izz="0.001951"/>
    </inertial>
  </link>

  <joint name="right_hip_pitch" type="revolute">
    <origin xyz="0.08837 0.00284 -0.01385" rpy="0 -0.261799 0"/>
    <parent link="right_hip_abad"/>
    <child link="right_upper_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="72" velocity="40"/>
  </joint>
  <link name="right_upper_leg">
    <inertial>
      <origin xyz="-0.001100 -0.026032 -0.078842" rpy="0 0 0"/>
      <mass value="2.634789"/>
      <inertia ixx="0.024489" ixy="-0.000068" ixz="-0.000512" iyy="0.026049" iyz="0.002657" izz="0.003812"/>
    </inertial>
  </link>

  <joint name="right_knee" type="revolute">
    <origin xyz="-0.01306 0 -0.24916" rpy="0 0 0"/>
    <parent link="right_upper_leg"/>
    <child link="right_lower_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="3" effort="144" velocity="20"/>
  </joint>
  <link name="right_lower_leg">
    <inertial>
      <origin xyz="0.005232 -0.000457 -0.131581" rpy="0 0 0"/>
      <mass value="0.346291"/>
      <inertia ixx="0.002952" ixy="0" ixz="-0.000083" iyy="0.002943" iyz="0.000033" izz="0.000238"/>
    </inertial>
  </link>

  <joint name="right_ankle" type="revolute">
    <origin xyz="0 0 -0.2785" rpy="0 0 0"/>
    <parent link="right_lower_leg"/>
    <child link="right_foot_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="68" velocity="24"/>
  </joint>
  <link name="right_foot_link">
    <inertial>
      <origin xyz="0.022696 0 -0.013879" rpy="0 0 0"/>
      <mass value="0.279583"/>
      <!-- Iyy: the CAD value 0.000806, not the reference's 0.08 (see the header comment) -->
      <inertia ixx="0.000092" ixy="0" ixz="0.000054" iyy="0.000806" iyz="0" izz="0.000769"/>
    </inertial>
  </link>

  <!-- sole frame {F}: directly below the ankle axis, on the lower faces of the toe and heel boxes -->
  <joint name="right_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_foot"/>
  </joint>
  <link name="right_foot"/>

  <joint name="right_toe_fixed" type="fixed">
    <origin xyz="0.085 0 -0.04" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_toe"/>
  </joint>
  <link name="right_toe">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.6667e-7" ixy="0" ixz="0" iyy="5.6667e-7" iyz="0" izz="6.6667e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.04 0.02"/>
      </geometry>
    </collision>
  </link>

  <joint name="right_heel_fixed" type="fixed">
    <origin xyz="-0.05 0 -0.04" rpy="0 0 0"/>
    <parent link="right_foot_link"/>
    <child link="right_heel"/>
  </joint>
  <link name="right_heel">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.6667e-7" ixy="0" ixz="0" iyy="3.3333e-7" iyz="0" izz="4.3333e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.06 0.04 0.02"/>
      </geometry>
    </collision>
  </link>

  <!-- ============================== left leg ============================== -->
  <joint name="left_hip_yaw" type="revolute">
    <origin xyz="0 0.082 0" rpy="0 -0.174533 0"/>
    <parent link="base"/>
    <child link="left_hip_yaw"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="left_hip_yaw">
    <inertial>
      <origin xyz="-0.065362 -0.000128 -0.063947" rpy="0 0 0"/>
      <mass value="0.842752"/>
      <inertia ixx="0.001502" ixy="0.000004" ixz="0.000533" iyy="0.001361" iyz="0" izz="0.001170"/>
    </inertial>
  </link>

  <joint name="left_hip_abad" type="revolute">
    <origin xyz="-0.06435 0 -0.07499" rpy="0 0.436332 0"/>
    <parent link="left_hip_yaw"/>
    <child link="left_hip_abad"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="left_hip_abad">
    <inertial>
      <origin xyz="0.067579 -0.013035 0.000132" rpy="0 0 0"/>
      <mass value="1.199631"/>
      <inertia ixx="0.001745" ixy="0.000003" ixz="-0.000082" iyy="0.003338" iyz="-0.000010" izz="0.001951"/>
    </inertial>
  </link>

  <joint name="left_hip_pitch" type="revolute">
    <origin xyz="0.08837 -0.00284 -0.01385" rpy="0 -0.261799 0"/>
    <parent link="left_hip_abad"/>
    <child link="left_upper_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="72" velocity="40"/>
  </joint>
  <link name="left_upper_leg">
    <inertial>
      <origin xyz="-0.001100 0.026032 -0.078842" rpy="0 0 0"/>
      <mass value="2.634789"/>
      <inertia ixx="0.024489" ixy="0.000068" ixz="0.000512" iyy="0.026049" iyz="0.002657" izz="0.003812"/>
    </inertial>
  </link>

  <joint name="left_knee" type="revolute">
    <origin xyz="-0.01306 0 -0.24916" rpy="0 0 0"/>
    <parent link="left_upper_leg"/>
    <child link="left_lower_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="3" effort="144" velocity="20"/>
  </joint>
  <link name="left_lower_leg">
    <inertial>
      <origin xyz="0.005232 0.000457 -0.131581" rpy="0 0 0"/>
      <mass value="0.346291"/>
      <inertia ixx="0.002952" ixy="0" ixz="0.000083" iyy="0.002943" iyz="0.000033" izz="0.000238"/>
    </inertial>
  </link>

  <joint name="left_ankle" type="revolute">
    <origin xyz="0 0 -0.2785" rpy="0 0 0"/>
    <parent link="left_lower_leg"/>
    <child link="left_foot_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="68" velocity="24"/>
  </joint>
  <link name="left_foot_link">
    <inertial>
      <origin xyz="0.022696 0 -0.013879" rpy="0 0 0"/>
      <mass value="0.279583"/>
      <!-- Iyy: the CAD value 0.000806, not the reference's 0.08 (see the header comment) -->
      <inertia ixx="0.000092" ixy="0" ixz="-0.000054" iyy="0.000806" iyz="0" izz="0.000769"/>
    </inertial>
  </link>

  <joint name="left_foot_fixed" type="fixed">
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_foot"/>
  </joint>
  <link name="left_foot"/>

  <joint name="left_toe_fixed" type="fixed">
    <origin xyz="0.085 0 -0.04" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_toe"/>
  </joint>
  <link name="left_toe">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.6667e-7" ixy="0" ixz="0" iyy="5.6667e-7" iyz="0" izz="6.6667e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.04 0.02"/>
      </geometry>
    </collision>
  </link>

  <joint name="left_heel_fixed" type="fixed">
    <origin xyz="-0.05 0 -0.04" rpy="0 0 0"/>
    <parent link="left_foot_link"/>
    <child link="left_heel"/>
  </joint>
  <link name="left_heel">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.6667e-7" ixy="0" ixz="0" iyy="3.3333e-7" iyz="0" izz="4.3333e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.06 0.04 0.02"/>
      </geometry>
    </collision>
  </link>

  <!-- ============================== right arm ============================== -->
  <joint name="right_shoulder_pitch" type="revolute">
    <origin xyz="0.01911 -0.17608 0.30392" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="right_shoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="right_shoulder">
    <inertial>
      <origin xyz="0.009518 -0.053027 0.000060" rpy="0 0 0"/>
      <mass value="0.788506"/>
      <inertia ixx="0.001363" ixy="-0.000024" ixz="0.000002" iyy="0.000759" iyz="0.000001" izz="0.000866"/>
    </inertial>
  </link>

  <joint name="right_shoulder_abad" type="revolute">
    <origin xyz="0 -0.05760 0" rpy="0 0 0"/>
    <parent link="right_shoulder"/>
    <child link="right_shoulder_2"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="right_shoulder_2">
    <inertial>
      <origin xyz="0.000117 -0.000122 -0.082758" rpy="0 0 0"/>
      <mass value="0.801249"/>
      <inertia ixx="0.001136" ixy="-0.000001" ixz="-0.000016" iyy="0.001175" iyz="0.000001" izz="0.001241"/>
    </inertial>
  </link>

  <joint name="right_shoulder_yaw" type="revolute">
    <origin xyz="0 0 -0.10250" rpy="0 0 0"/>
    <parent link="right_shoulder_2"/>
    <child link="right_upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="-0.000073 0.016471 -0.063210" rpy="0 0 0"/>
      <mass value="0.905588"/>
      <inertia ixx="0.001353" ixy="-0.000002" ixz="-0.000001" iyy="0.001804" iyz="-0.000061" izz="0.000796"/>
    </inertial>
  </link>

  <joint name="right_elbow" type="revolute">
    <origin xyz="0 0 -0.15750" rpy="0 0 0"/>
    <parent link="right_upper_arm"/>
    <child link="right_lower_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="55" velocity="30"/>
  </joint>
  <link name="right_lower_arm">
    <inertial>
      <origin xyz="-0.007103 -0.000073 -0.099203" rpy="0 0 0"/>
      <mass value="0.348390"/>
      <inertia ixx="0.003400" ixy="0" ixz="-0.000049" iyy="0.003453" iyz="-0.000002" izz="0.000078"/>
    </inertial>
  </link>

  <joint name="right_hand_fixed" type="fixed">
    <origin xyz="0 0 -0.27" rpy="0 0 0"/>
    <parent link="right_lower_arm"/>
    <child link="right_hand"/>
  </joint>
  <link name="right_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="2.5e-7" ixy="0" ixz="0" iyy="2.5e-7" iyz="0" izz="2.5e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079 0 0"/>
      <geometry>
        <cylinder radius="0.025" length="0.015"/>
      </geometry>
    </collision>
  </link>

  <!-- ============================== left arm ============================== -->
  <joint name="left_shoulder_pitch" type="revolute">
    <origin xyz="0.01911 0.17608 0.30392" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="left_shoulder"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="left_shoulder">
    <inertial>
      <origin xyz="0.009518 0.053027 0.000060" rpy="0 0 0"/>
      <mass value="0.788506"/>
      <inertia ixx="0.001363" ixy="0.000024" ixz="-0.000002" iyy="0.000759" iyz="0.000001" izz="0.000866"/>
    </inertial>
  </link>

  <joint name="left_shoulder_abad" type="revolute">
    <origin xyz="0 0.05760 0" rpy="0 0 0"/>
    <parent link="left_shoulder"/>
    <child link="left_shoulder_2"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="left_shoulder_2">
    <inertial>
      <origin xyz="0.000117 0.000122 -0.082758" rpy="0 0 0"/>
      <mass value="0.801249"/>
      <inertia ixx="0.001136" ixy="0.000001" ixz="0.000016" iyy="0.001175" iyz="0.000001" izz="0.001241"/>
    </inertial>
  </link>

  <joint name="left_shoulder_yaw" type="revolute">
    <origin xyz="0 0 -0.10250" rpy="0 0 0"/>
    <parent link="left_shoulder_2"/>
    <child link="left_upper_arm"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="34" velocity="48"/>
  </joint>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="-0.000073 -0.016471 -0.063210" rpy="0 0 0"/>
      <mass value="0.905588"/>
      <inertia ixx="0.001353" ixy="0.000002" ixz="0.000001" iyy="0.001804" iyz="-0.000061" izz="0.000796"/>
    </inertial>
  </link>

  <joint name="left_elbow" type="revolute">
    <origin xyz="0 0 -0.15750" rpy="0 0 0"/>
    <parent link="left_upper_arm"/>
    <child link="left_lower_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="55" velocity="30"/>
  </joint>
  <link name="left_lower_arm">
    <inertial>
      <origin xyz="-0.007103 -0.000073 -0.099203" rpy="0 0 0"/>
      <mass value="0.348390"/>
      <inertia ixx="0.003400" ixy="0" ixz="-0.000049" iyy="0.003453" iyz="-0.000002" izz="0.000078"/>
    </inertial>
  </link>

  <joint name="left_hand_fixed" type="fixed">
    <origin xyz="0 0 -0.27" rpy="0 0 0"/>
    <parent link="left_lower_arm"/>
    <child link="left_hand"/>
  </joint>
  <link name="left_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="2.5e-7" ixy="0" ixz="0" iyy="2.5e-7" iyz="0" izz="2.5e-7"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.57079 0 0"/>
      <geometry>
        <cylinder radius="0.025" length="0.015"/>
      </geometry>
    </collision>
  </link>

  <!-- Read by stride's loader only: the standing posture of RobotModel::nominalConfiguration(). The
       base height is computed so that the lowest sole frame is at z = 0. Joints not listed are 0. -->
  <stride_nominal_posture>
    <joint name="right_hip_pitch" position="-0.4"/>
    <joint name="right_knee" position="0.9"/>
    <joint name="right_ankle" position="-0.5"/>
    <joint name="left_hip_pitch" position="-0.4"/>
    <joint name="left_knee" position="0.9"/>
    <joint name="left_ankle" position="-0.5"/>
  </stride_nominal_posture>
</robot>
