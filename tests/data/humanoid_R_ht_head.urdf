<?xml version="1.0" encoding="utf-8"?>

<!-- URDF for MIT Humanoid
Version Specifics: "Reduced" and "Heel-Toe"
Reduced: collision geometries only on feet, hands, and torso
Heel-Toe: separate heel and toe contacts -->

<!-- tests/data snippet: the first two links and the first joint of the public MIT Humanoid
     reference URDF humanoid_R_ht.urdf (from legged_gym / pkGym), verbatim up to the joint
     06_left_hip_yaw, then closed. test_model_loading checks that stride's URDF reader rejects it
     at its first bad value, the mass " 0.842752" (a leading space) of link "left_hip_yaw".

     Copyright (c) 2021, ETH Zurich, Nikita Rudin
     Copyright (c) 2021, NVIDIA CORPORATION & AFFILIATES
     All rights reserved.

     Redistribution and use in source and binary forms, with or without modification,
     are permitted provided that the following conditions are met:

     1. Redistributions of source code must retain the above copyright notice,
        this list of conditions and the following disclaimer.

     2. Redistributions in binary form must reproduce the above copyright notice,
        this list of conditions and the following disclaimer in the documentation
        and/or other materials provided with the distribution.

     3. Neither the name of the copyright holder nor the names of its contributors
        may be used to endorse or promote products derived from this software without
        specific prior written permission.

     THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS "AS IS" AND
     ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED
     WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
     DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDER OR CONTRIBUTORS BE LIABLE FOR
     ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES
     (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES;
     LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND
     ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT
     (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS
     SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE. -->
<robot name="humanoid">
  <link name="base">
    <inertial>
      <origin
        xyz="0.009598 0.000935 0.151714"
        rpy="0 0 0" />
      <mass value="7.954054" />
      <inertia
        ixx="0.168459"
        ixy="0.000124"
        ixz="0.006493"
        iyy="0.101358"
        iyz="0.000278"
        izz="0.091754" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="meshes_v3/torso.stl" scale="0.001 0.001 0.001" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.752941176470588 0.752941176470588 0.752941176470588 1" />
      </material>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0.023 0. 0.08"/>
      <geometry>
        <box size="0.15 0.3 0.35"/>
      </geometry>
    </collision>
  </link>
  <link
    name="left_hip_yaw">
    <inertial>
      <origin
        xyz="-0.065362  -0.000128  -0.063947"
        rpy="0 0 0" />
      <mass value=" 0.842752" />
      <inertia
        ixx="0.001502 "
        ixy="0.000004 "
        ixz="0.000533"
        iyy="0.001361 "
        iyz="0.000000"
        izz="0.001170" />
    </inertial>
    <visual>
      <origin
        xyz="0 0 0"
        rpy="0 0 0" />
      <geometry>
        <mesh
          filename="meshes_v3/left_hip_yaw.stl" scale="0.001 0.001 0.001" />
      </geometry>
      <material
        name="">
        <color
          rgba="0.52941176470588 0.752941176470588 0.2941176470588 1" />
      </material>
    </visual>
  </link>
  <joint
    name="06_left_hip_yaw"
    type="revolute">
    <origin
      xyz="0 0.082 0"
      rpy="0 -0.174533 0" />
    <parent link="base" />
    <child link="left_hip_yaw" />
    <axis xyz="0 0 -1" />
    <limit effort="34" lower="-3" upper="3" velocity="48"/>
  </joint>
</robot>
