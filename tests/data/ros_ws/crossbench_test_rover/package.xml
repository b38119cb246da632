<?xml version="1.0"?>
<package format="2">
  <name>crossbench_test_rover</name>
  <version>0.0.1</version>
  <description>A six-wheel test robot laid out as a ROS package, for package:// lookups.</description>
  <maintainer email="dev@crossbench.invalid">crossbench</maintainer>
  <license>BSD-3-Clause</license>
</package>
