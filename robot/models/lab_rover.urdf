<?xml version="1.0"?>
<!-- Crossbench lab rover: the field rover geared for the report's indoor speed limit of
     3 m/s (wheels to 20 rad/s, 3.4 m/s on 0.17 m tyres); otherwise the same four-wheel
     skid-steer platform of 0.8 x 0.6 m, 48 kg, with a mast carrying the laser. The base frame sits on the wheel axles, x forward, z up; the
     chassis clears the ground by 0.2 m. -->
<robot name="lab_rover">
  <link name="base_link">
    <inertial>
      <!-- batteries sit 14 mm aft so that the whole rover, mast included, balances over
           the middle of its wheelbase -->
      <origin xyz="-0.0139 0 0.13"/>
      <mass value="36.0"/>
      <!-- solid box 0.8 x 0.6 x 0.2: I = m/12 (b^2 + c^2) -->
      <inertia ixx="1.2" ixy="0" ixz="0" iyy="2.04" iyz="0" izz="3.0"/>
    </inertial>
    <visual><origin xyz="0 0 0.13"/><geometry><box size="0.8 0.6 0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.13"/><geometry><box size="0.8 0.6 0.2"/></geometry></collision>
  </link>

  <link name="mast_link">
    <inertial>
      <origin xyz="0 0 0.25"/>
      <mass value="2.0"/>
      <inertia ixx="0.0421" ixy="0" ixz="0" iyy="0.0421" iyz="0" izz="0.0008"/>
    </inertial>
    <visual><origin xyz="0 0 0.25"/><geometry><box size="0.05 0.05 0.5"/></geometry></visual>
    <collision><origin xyz="0 0 0.25"/><geometry><box size="0.05 0.05 0.5"/></geometry></collision>
  </link>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/><child link="mast_link"/>
    <origin xyz="0.25 0 0.205"/>
  </joint>

  <link name="laser_mount"/>
  <joint name="laser_mount_joint" type="fixed">
    <parent link="mast_link"/><child link="laser_mount"/>
    <origin xyz="0 0 0.55"/>
  </joint>

  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu_link"/>
    <origin xyz="0 0 0.1"/>
  </joint>

  <!-- Wheels: r = 0.17 m, 0.12 m wide, 2.5 kg; solid cylinder inertia, axis along y. -->
  <link name="front_left_wheel">
    <inertial><mass value="2.5"/><inertia ixx="0.0211" ixy="0" ixz="0" iyy="0.0361" iyz="0" izz="0.0211"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel"/>
    <origin xyz="0.28 0.37 0"/><axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="front_right_wheel">
    <inertial><mass value="2.5"/><inertia ixx="0.0211" ixy="0" ixz="0" iyy="0.0361" iyz="0" izz="0.0211"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></collision>
  </link>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel"/>
    <origin xyz="0.28 -0.37 0"/><axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="rear_left_wheel">
    <inertial><mass value="2.5"/><inertia ixx="0.0211" ixy="0" ixz="0" iyy="0.0361" iyz="0" izz="0.0211"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="-0.28 0.37 0"/><axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>

  <link name="rear_right_wheel">
    <inertial><mass value="2.5"/><inertia ixx="0.0211" ixy="0" ixz="0" iyy="0.0361" iyz="0" izz="0.0211"/></inertial>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></visual>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.17" length="0.12"/></geometry></collision>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="-0.28 -0.37 0"/><axis xyz="0 1 0"/>
    <limit effort="40" velocity="20"/>
  </joint>
</robot>
