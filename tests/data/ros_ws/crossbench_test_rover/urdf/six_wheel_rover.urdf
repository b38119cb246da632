<?xml version="1.0"?>
<!-- A six-wheel test rover with sphere wheels and a mesh chassis, laid out the way expanded
     URDF from a ROS package is: package:// mesh paths, a base_footprint root, right-side
     wheel axes pointing -y, and middle wheels without <limit> (scenario defaults apply). -->
<robot name="six_wheel_rover">
  <link name="base_footprint"/>
  <joint name="footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.12"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="30.0"/>
      <inertia ixx="0.725" ixy="0" ixz="0" iyy="2.6" iyz="0" izz="3.125"/>
    </inertial>
    <visual><geometry><mesh filename="package://crossbench_test_rover/meshes/chassis_visual.dae"/></geometry></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><mesh filename="package://crossbench_test_rover/meshes/chassis.stl"/></geometry></collision>
  </link>
  <link name="sensor_head"/>
  <joint name="head_joint" type="revolute">
    <parent link="base_link"/><child link="sensor_head"/>
    <origin xyz="0.4 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>

  <link name="left_front_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="left_front_joint" type="continuous"><parent link="base_link"/><child link="left_front_wheel"/>
    <origin xyz="0.4 0.32 0"/><axis xyz="0 1 0"/><limit effort="15" velocity="8"/></joint>
  <link name="left_middle_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="left_middle_joint" type="continuous"><parent link="base_link"/><child link="left_middle_wheel"/>
    <origin xyz="0 0.32 0"/><axis xyz="0 1 0"/></joint>
  <link name="left_rear_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="left_rear_joint" type="continuous"><parent link="base_link"/><child link="left_rear_wheel"/>
    <origin xyz="-0.4 0.32 0"/><axis xyz="0 1 0"/><limit effort="15" velocity="8"/></joint>

  <link name="right_front_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="right_front_joint" type="continuous"><parent link="base_link"/><child link="right_front_wheel"/>
    <origin xyz="0.4 -0.32 0"/><axis xyz="0 -1 0"/><limit effort="15" velocity="8"/></joint>
  <link name="right_middle_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="right_middle_joint" type="continuous"><parent link="base_link"/><child link="right_middle_wheel"/>
    <origin xyz="0 -0.32 0"/><axis xyz="0 -1 0"/></joint>
  <link name="right_rear_wheel"><inertial><mass value="1.0"/><inertia ixx="0.00576" ixy="0" ixz="0" iyy="0.00576" iyz="0" izz="0.00576"/></inertial>
    <collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <joint name="right_rear_joint" type="continuous"><parent link="base_link"/><child link="right_rear_wheel"/>
    <origin xyz="-0.4 -0.32 0"/><axis xyz="0 -1 0"/><limit effort="15" velocity="8"/></joint>
</robot>
