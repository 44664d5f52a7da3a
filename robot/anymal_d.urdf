<?xml version="1.0" encoding="utf-8"?>
<!--
Herd's lumped description of ANYmal D, written by the herd model command (write-urdf option)
from the upstream anymal.urdf with the joints inspection_payload_mount_to_pan and
inspection_payload_pan_to_tilt frozen: one link per moving body (its fixed links and the frozen
inspection payload lumped into it: mass, centre of mass, inertia, collision primitives), the
upstream joint limits, no visuals, no meshes. Regenerate it rather than edit it by hand.

Its figures are derived from anymal_d_simple_description by ANYbotics
(https://github.com/ANYbotics/anymal_d_simple_description), used under this licence:

Copyright 2023, ANYbotics AG.

Redistribution and use in source and binary forms, with or without
modification, are permitted provided that the following conditions
are met:

1. Redistributions of source code must retain the above copyright
   notice, this list of conditions and the following disclaimer.

2. Redistributions in binary form must reproduce the above copyright
   notice, this list of conditions and the following disclaimer in
   the documentation and/or other materials provided with the
   distribution.

3. Neither the name of the copyright holder nor the names of its
   contributors may be used to endorse or promote products derived
   from this software without specific prior written permission.

THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS
"AS IS" AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT
LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR
A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT
HOLDER OR CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL,
SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT
LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES; LOSS OF USE,
DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY
THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT
(INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.
-->
<robot name="anymal">
  <link name="base">
    <inertial>
      <origin xyz="0.013346825212837869 -3.2810329492513981e-05 0.027310101329563498" rpy="0 0 0"/>
      <mass value="31.851710000000001"/>
      <inertia ixx="0.53203958999325274" ixy="0.0088415329445174721" ixz="-0.15669447150269541" iyy="1.8726712927335361" iyz="0.0057910739635660098" izz="1.6997436959553893"/>
    </inertial>
    <collision name="base/0">
      <origin xyz="0 0 0.016" rpy="0 -0 0"/>
      <geometry>
        <box size="0.89400000000000002 0.1615 0.25600000000000001"/>
      </geometry>
    </collision>
    <collision name="base/1">
      <origin xyz="0.23529999999999995 0.080750000000000002 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.088999999999999996" length="0.1482"/>
      </geometry>
    </collision>
    <collision name="base/2">
      <origin xyz="0.23529999999999995 -0.080750000000000002 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.088999999999999996" length="0.1482"/>
      </geometry>
    </collision>
    <collision name="base/3">
      <origin xyz="-0.23529999999999995 0.080750000000000002 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.088999999999999996" length="0.1482"/>
      </geometry>
    </collision>
    <collision name="base/4">
      <origin xyz="-0.23529999999999995 -0.080750000000000002 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.088999999999999996" length="0.1482"/>
      </geometry>
    </collision>
    <collision name="lidar/0">
      <origin xyz="-0.31 0 0.1585" rpy="0 -0 3.1415926535897927"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.13550000000000001"/>
      </geometry>
    </collision>
    <collision name="inspection_payload_mount/0">
      <origin xyz="0.14252999999999999 0 0.091999999999999998" rpy="0 -0 0"/>
      <geometry>
        <box size="0.16 0.13500000000000001 0.014999999999999999"/>
      </geometry>
    </collision>
    <collision name="inspection_payload_pan/0">
      <origin xyz="0.14252999999999999 0 0.23999999999999999" rpy="0 -0 0"/>
      <geometry>
        <box size="0.17999999999999999 0.23999999999999999 0.20999999999999999"/>
      </geometry>
    </collision>
  </link>
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.30399999999999999 0.109 0" rpy="0 -0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.7853985" upper="0.61086549999999995" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.035046993385447985 -0.0012267670693707977 0" rpy="0 0 0"/>
      <mass value="0.36586000000000002"/>
      <inertia ixx="0.00023852349752008967" ixy="3.255359443776308e-06" ixz="1.268e-08" iyy="0.00055824567169272398" iyz="1.8110000000000001e-08" izz="0.0004433211192128136"/>
    </inertial>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.069000000000000006 0.0060000000000000001 0" rpy="0 -0 -1.5707963267948963"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="-0.090511296130314486 -8.7954834184160528e-05 -0.14018802412220879" rpy="0 0 0"/>
      <mass value="5.1322000000000001"/>
      <inertia ixx="0.10488022625148492" ixy="-0.00014199042026044235" ixz="-0.020059450310719536" iyy="0.10795878100613152" iyz="0.00040300044772121284" izz="0.013932880752805674"/>
    </inertial>
    <collision name="LF_HFE_drive/0">
      <origin xyz="-0.059499999999999997 0 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
    <collision name="LF_thigh_fixed/0">
      <origin xyz="-0.10519500000000001 2.3357982215088671e-17 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="LF_thigh_fixed/1">
      <origin xyz="-0.095130000000000006 2.112310326651823e-17 -0.14249999999999999" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <box size="0.092999999999999999 0.063 0.28499999999999998"/>
      </geometry>
    </collision>
    <collision name="LF_thigh_fixed/2">
      <origin xyz="-0.085065000000000016 1.8888224317947792e-17 -0.28499999999999998" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="LF_KFE_drive/0">
      <origin xyz="-0.121 1.3655743202889425e-17 -0.28499999999999998" rpy="-1.2246467991473535e-16 1.5707963267948963 3.1415926535897927"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="-0.18049999999999999 4.007905118896815e-17 -0.28499999999999998" rpy="0 -0 3.1415926535897927"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.008085910952536508 -0.050933546571521902 -0.090019344707153434" rpy="0 0 0"/>
      <mass value="0.79597999999999991"/>
      <inertia ixx="0.018910891600892224" ixy="-5.4325398908618546e-05" ixz="6.2295554051153561e-05" iyy="0.016664970954933165" iyz="-0.0035490352838018911" izz="0.0025312080262209968"/>
    </inertial>
    <collision name="LF_shank_fixed/0">
      <origin xyz="0 0 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070999999999999994" length="0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="LF_shank_fixed/1">
      <origin xyz="1.4747092436095955e-17 -0.066415000000000002 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <box size="0.13283 0.083019999999999997 0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="LF_FOOT/0">
      <origin xyz="0.0053588469363002322 -0.10000000000000001 -0.16421680313407733" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.017500000000000002" length="0.39572000000000002"/>
      </geometry>
    </collision>
    <collision name="LF_FOOT/1">
      <origin xyz="0.014108846936300231 -0.10000000000000001 -0.36207680313407731" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <sphere radius="0.031454999999999997"/>
      </geometry>
    </collision>
  </link>
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.30399999999999999 -0.109 0" rpy="0 -0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.61086549999999995" upper="0.7853985" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.035046993385447985 0.0012267670693707977 0" rpy="0 0 0"/>
      <mass value="0.36586000000000002"/>
      <inertia ixx="0.00023852349752008967" ixy="-3.255359443776308e-06" ixz="1.268e-08" iyy="0.00055824567169272398" iyz="-1.8110000000000001e-08" izz="0.0004433211192128136"/>
    </inertial>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.069000000000000006 -0.0060000000000000001 0" rpy="0 -0 1.5707963267948963"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="-0.090511296130314486 8.7954834184160514e-05 -0.14018802412220879" rpy="0 0 0"/>
      <mass value="5.1322000000000001"/>
      <inertia ixx="0.10488022625148491" ixy="0.00028126774533244233" ixz="-0.020059450310719536" iyy="0.10795878100613152" iyz="-0.00024219466972121286" izz="0.013932880752805672"/>
    </inertial>
    <collision name="RF_HFE_drive/0">
      <origin xyz="-0.059499999999999997 0 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
    <collision name="RF_thigh_fixed/0">
      <origin xyz="-0.10519500000000001 -2.3357982215088671e-17 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="RF_thigh_fixed/1">
      <origin xyz="-0.095130000000000006 -2.112310326651823e-17 -0.14249999999999999" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <box size="0.092999999999999999 0.063 0.28499999999999998"/>
      </geometry>
    </collision>
    <collision name="RF_thigh_fixed/2">
      <origin xyz="-0.085065000000000016 -1.8888224317947792e-17 -0.28499999999999998" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="RF_KFE_drive/0">
      <origin xyz="-0.121 -1.3655743202889425e-17 -0.28499999999999998" rpy="1.2246467991473535e-16 1.5707963267948963 -3.1415926535897927"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="-0.18049999999999999 -4.007905118896815e-17 -0.28499999999999998" rpy="0 -0 -3.1415926535897927"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.008085910952536508 0.050933546571521902 -0.090019344707153434" rpy="0 0 0"/>
      <mass value="0.79597999999999991"/>
      <inertia ixx="0.018910891600892224" ixy="5.4325398908618546e-05" ixz="6.2295554051153561e-05" iyy="0.016664970954933165" iyz="0.0035490352838018911" izz="0.0025312080262209968"/>
    </inertial>
    <collision name="RF_shank_fixed/0">
      <origin xyz="0 0 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070999999999999994" length="0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="RF_shank_fixed/1">
      <origin xyz="1.4747092436095955e-17 0.066415000000000002 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <box size="0.13283 0.083019999999999997 0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="RF_FOOT/0">
      <origin xyz="0.0053588469363002322 0.10000000000000001 -0.16421680313407733" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.017500000000000002" length="0.39572000000000002"/>
      </geometry>
    </collision>
    <collision name="RF_FOOT/1">
      <origin xyz="0.014108846936300231 0.10000000000000001 -0.36207680313407731" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <sphere radius="0.031454999999999997"/>
      </geometry>
    </collision>
  </link>
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.30399999999999999 0.109 0" rpy="0 -0 -3.1415926535897931"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.7853985" upper="0.61086549999999995" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="0.035046993385447985 0.0012267670693708018 0" rpy="0 0 0"/>
      <mass value="0.36586000000000002"/>
      <inertia ixx="0.00023852349752008967" ixy="-3.2553594437763469e-06" ixz="1.2680000000000002e-08" iyy="0.00055824567169272398" iyz="-1.8110000000000001e-08" izz="0.0004433211192128136"/>
    </inertial>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="0.069000000000000006 -0.0059999999999999915 0" rpy="0 -0 1.570796326794897"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="-0.090511296130314486 8.7954834184180545e-05 -0.14018802412220879" rpy="0 0 0"/>
      <mass value="5.1322000000000001"/>
      <inertia ixx="0.10488022625148491" ixy="0.00028126774533244369" ixz="-0.020059450310719536" iyy="0.10795878100613152" iyz="-0.00024219466972120405" izz="0.013932880752805672"/>
    </inertial>
    <collision name="LH_HFE_drive/0">
      <origin xyz="-0.059499999999999997 0 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
    <collision name="LH_thigh_fixed/0">
      <origin xyz="-0.10519500000000001 2.3357982215088671e-17 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="LH_thigh_fixed/1">
      <origin xyz="-0.095130000000000006 2.112310326651823e-17 -0.14249999999999999" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <box size="0.092999999999999999 0.063 0.28499999999999998"/>
      </geometry>
    </collision>
    <collision name="LH_thigh_fixed/2">
      <origin xyz="-0.085065000000000016 1.8888224317947792e-17 -0.28499999999999998" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="LH_KFE_drive/0">
      <origin xyz="-0.121 1.3655743202889425e-17 -0.28499999999999998" rpy="-1.2246467991473535e-16 1.5707963267948963 3.1415926535897927"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="-0.18049999999999999 4.007905118896815e-17 -0.28499999999999998" rpy="0 -0 3.1415926535897927"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="0.0080859109525364837 0.050933546571521909 -0.090019344707153434" rpy="0 0 0"/>
      <mass value="0.79597999999999991"/>
      <inertia ixx="0.018910891600892224" ixy="5.4325398908619481e-05" ixz="6.2295554051152124e-05" iyy="0.016664970954933165" iyz="0.0035490352838018907" izz="0.0025312080262209968"/>
    </inertial>
    <collision name="LH_shank_fixed/0">
      <origin xyz="0 0 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070999999999999994" length="0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="LH_shank_fixed/1">
      <origin xyz="-1.4747092436095955e-17 0.066415000000000002 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <box size="0.13283 0.083019999999999997 0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="LH_FOOT/0">
      <origin xyz="0.0053588469363001906 0.10000000000000001 -0.16421680313407733" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.017500000000000002" length="0.39572000000000002"/>
      </geometry>
    </collision>
    <collision name="LH_FOOT/1">
      <origin xyz="0.01410884693630019 0.10000000000000001 -0.36207680313407731" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <sphere radius="0.031454999999999997"/>
      </geometry>
    </collision>
  </link>
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.30399999999999999 -0.109 0" rpy="0 -0 -3.1415926535897931"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.61086549999999995" upper="0.7853985" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="0.035046993385447985 -0.0012267670693707933 0" rpy="0 0 0"/>
      <mass value="0.36586000000000002"/>
      <inertia ixx="0.00023852349752008967" ixy="3.2553594437762682e-06" ixz="1.2679999999999998e-08" iyy="0.00055824567169272398" iyz="1.8110000000000001e-08" izz="0.0004433211192128136"/>
    </inertial>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="0.069000000000000006 0.0060000000000000088 0" rpy="0 -0 -1.5707963267948968"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="-0.090511296130314486 -8.7954834184180545e-05 -0.14018802412220879" rpy="0 0 0"/>
      <mass value="5.1322000000000001"/>
      <inertia ixx="0.10488022625148492" ixy="-0.00014199042026044367" ixz="-0.020059450310719536" iyy="0.10795878100613152" iyz="0.00040300044772120401" izz="0.013932880752805674"/>
    </inertial>
    <collision name="RH_HFE_drive/0">
      <origin xyz="-0.059499999999999997 0 0" rpy="0 1.5707963267948963 0"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
    <collision name="RH_thigh_fixed/0">
      <origin xyz="-0.10519500000000001 -2.3357982215088671e-17 0" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="RH_thigh_fixed/1">
      <origin xyz="-0.095130000000000006 -2.112310326651823e-17 -0.14249999999999999" rpy="0 -0 -1.5707963267948963"/>
      <geometry>
        <box size="0.092999999999999999 0.063 0.28499999999999998"/>
      </geometry>
    </collision>
    <collision name="RH_thigh_fixed/2">
      <origin xyz="-0.085065000000000016 -1.8888224317947792e-17 -0.28499999999999998" rpy="1.5707963267948963 -0 -1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070000000000000007" length="0.083130000000000009"/>
      </geometry>
    </collision>
    <collision name="RH_KFE_drive/0">
      <origin xyz="-0.121 -1.3655743202889425e-17 -0.28499999999999998" rpy="1.2246467991473535e-16 1.5707963267948963 -3.1415926535897927"/>
      <geometry>
        <cylinder radius="0.053749999999999999" length="0.11899999999999999"/>
      </geometry>
    </collision>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="-0.18049999999999999 -4.007905118896815e-17 -0.28499999999999998" rpy="0 -0 -3.1415926535897927"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-9.4247779607693793" upper="9.4247779607693793" effort="80" velocity="8.5"/>
    <dynamics damping="0"/>
  </joint>
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="0.0080859109525364837 -0.050933546571521909 -0.090019344707153434" rpy="0 0 0"/>
      <mass value="0.79597999999999991"/>
      <inertia ixx="0.018910891600892224" ixy="-5.4325398908619481e-05" ixz="6.2295554051152124e-05" iyy="0.016664970954933165" iyz="-0.0035490352838018907" izz="0.0025312080262209968"/>
    </inertial>
    <collision name="RH_shank_fixed/0">
      <origin xyz="0 0 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.070999999999999994" length="0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="RH_shank_fixed/1">
      <origin xyz="-1.4747092436095955e-17 -0.066415000000000002 0" rpy="1.5707963267948963 -0 1.5707963267948963"/>
      <geometry>
        <box size="0.13283 0.083019999999999997 0.057320000000000003"/>
      </geometry>
    </collision>
    <collision name="RH_FOOT/0">
      <origin xyz="0.0053588469363001906 -0.10000000000000001 -0.16421680313407733" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <cylinder radius="0.017500000000000002" length="0.39572000000000002"/>
      </geometry>
    </collision>
    <collision name="RH_FOOT/1">
      <origin xyz="0.01410884693630019 -0.10000000000000001 -0.36207680313407731" rpy="0 -0 1.5707963267948963"/>
      <geometry>
        <sphere radius="0.031454999999999997"/>
      </geometry>
    </collision>
  </link>
</robot>
