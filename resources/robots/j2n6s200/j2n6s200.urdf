<?xml version="1.0"?>
<!-- Kinova Jaco2 6-DoF, 2-finger gripper (j2n6s200), authored for InkStudio from the
     classic DH table in DESIGN.md by tools/make_j2n6s200.py. Link frame k is DH frame
     k-1 rotated by joint k; j2n6s200_end_effector is DH frame 6 (between the fingertips,
     z = approach direction, fingers close along y). Masses are approximate. -->
<robot name="j2n6s200">
  <link name="j2n6s200_link_base">
    <inertial><mass value="0.46"/><origin xyz="0 0 0"/><inertia ixx="0.00084" ixy="0" ixz="0" iyy="0.00084" iyz="0" izz="0.000575"/></inertial>
    <visual><geometry><mesh filename="meshes/base.obj"/></geometry><material name="ring"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/base.obj"/></geometry></collision>
  </link>
  <link name="j2n6s200_link_1">
    <inertial><mass value="0.7477"/><origin xyz="0 0 0"/><inertia ixx="0.00189" ixy="0" ixz="0" iyy="0.00189" iyz="0" izz="0.000757"/></inertial>
    <visual><geometry><mesh filename="meshes/link_1.obj"/></geometry><material name="carbon"><color rgba="0.25 0.25 0.28 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_1.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_1" type="continuous">
    <parent link="j2n6s200_link_base"/><child link="j2n6s200_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit effort="40" velocity="0.628318530717959"/>
  </joint>
  <link name="j2n6s200_link_2">
    <inertial><mass value="0.99"/><origin xyz="0 0 0"/><inertia ixx="0.0143" ixy="0" ixz="0" iyy="0.0143" iyz="0" izz="0.000792"/></inertial>
    <visual><geometry><mesh filename="meshes/link_2.obj"/></geometry><material name="ring"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_2.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_2" type="revolute">
    <parent link="j2n6s200_link_1"/><child link="j2n6s200_link_2"/>
    <origin xyz="0 0 0.2755" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.820304748437335" upper="5.46288055874225" effort="40" velocity="0.628318530717959"/>
  </joint>
  <link name="j2n6s200_link_3">
    <inertial><mass value="0.6763"/><origin xyz="0 0 0"/><inertia ixx="0.00041" ixy="0" ixz="0" iyy="0.00041" iyz="0" izz="0.000414"/></inertial>
    <visual><geometry><mesh filename="meshes/link_3.obj"/></geometry><material name="carbon"><color rgba="0.25 0.25 0.28 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_3.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_3" type="revolute">
    <parent link="j2n6s200_link_2"/><child link="j2n6s200_link_3"/>
    <origin xyz="0 -0.41 0" rpy="3.14159265358979 0 -1.5707963267949"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.331612557878923" upper="5.95157274930066" effort="40" velocity="0.628318530717959"/>
  </joint>
  <link name="j2n6s200_link_4">
    <inertial><mass value="0.426"/><origin xyz="0 0 0"/><inertia ixx="0.00232" ixy="0" ixz="0" iyy="0.00232" iyz="0" izz="0.000192"/></inertial>
    <visual><geometry><mesh filename="meshes/link_4.obj"/></geometry><material name="ring"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_4.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_4" type="continuous">
    <parent link="j2n6s200_link_3"/><child link="j2n6s200_link_4"/>
    <origin xyz="0 0 -0.0098" rpy="1.5707963267949 0 1.5707963267949"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.837758040957278"/>
  </joint>
  <link name="j2n6s200_link_5">
    <inertial><mass value="0.426"/><origin xyz="0 0 0"/><inertia ixx="0.000356" ixy="0" ixz="0" iyy="0.000356" iyz="0" izz="0.000192"/></inertial>
    <visual><geometry><mesh filename="meshes/link_5.obj"/></geometry><material name="carbon"><color rgba="0.25 0.25 0.28 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_5.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_5" type="continuous">
    <parent link="j2n6s200_link_4"/><child link="j2n6s200_link_5"/>
    <origin xyz="0 0 -0.25008" rpy="1.0471975511966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.837758040957278"/>
  </joint>
  <link name="j2n6s200_link_6">
    <inertial><mass value="0.5"/><origin xyz="0 0 0"/><inertia ixx="0.000217" ixy="0" ixz="0" iyy="0.000217" iyz="0" izz="0.000225"/></inertial>
    <visual><geometry><mesh filename="meshes/link_6.obj"/></geometry><material name="ring"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/link_6.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_6" type="continuous">
    <parent link="j2n6s200_link_5"/><child link="j2n6s200_link_6"/>
    <origin xyz="0 0 -0.08556" rpy="1.0471975511966 0 -3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.837758040957278"/>
  </joint>
  <link name="j2n6s200_end_effector">
    <inertial><mass value="0.6"/><origin xyz="0 0 0"/><inertia ixx="0.000904" ixy="0" ixz="0" iyy="0.000904" iyz="0" izz="0.000368"/></inertial>
    <visual><geometry><mesh filename="meshes/hand.obj"/></geometry><material name="ring"><color rgba="0.6 0.6 0.65 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/hand.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_end_effector" type="fixed">
    <parent link="j2n6s200_link_6"/><child link="j2n6s200_end_effector"/>
    <origin xyz="0 0 -0.20278" rpy="3.14159265358979 0 1.5707963267949"/>
  </joint>
  <link name="j2n6s200_link_finger_1">
    <inertial><mass value="0.05"/><origin xyz="0 0 0"/><inertia ixx="2.17e-05" ixy="0" ixz="0" iyy="2.17e-05" iyz="0" izz="2.5e-06"/></inertial>
    <visual><geometry><mesh filename="meshes/finger.obj"/></geometry><material name="carbon"><color rgba="0.25 0.25 0.28 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/finger.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_finger_1" type="revolute">
    <parent link="j2n6s200_end_effector"/><child link="j2n6s200_link_finger_1"/>
    <origin xyz="0 0.05 -0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.4" effort="2" velocity="1.0"/>
  </joint>
  <link name="j2n6s200_link_finger_2">
    <inertial><mass value="0.05"/><origin xyz="0 0 0"/><inertia ixx="2.17e-05" ixy="0" ixz="0" iyy="2.17e-05" iyz="0" izz="2.5e-06"/></inertial>
    <visual><geometry><mesh filename="meshes/finger.obj"/></geometry><material name="carbon"><color rgba="0.25 0.25 0.28 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/finger.obj"/></geometry></collision>
  </link>
  <joint name="j2n6s200_joint_finger_2" type="revolute">
    <parent link="j2n6s200_end_effector"/><child link="j2n6s200_link_finger_2"/>
    <origin xyz="0 -0.05 -0.07" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="1.4" effort="2" velocity="1.0"/>
  </joint>
</robot>
