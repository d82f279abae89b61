<?xml version="1.0"?>
<!-- A 1-DOF arm: a 2 kg carriage on a horizontal prismatic joint along x, damped 20 N*s/m
     (the force loop's test bench of docs/force_control.md and scenarios/contact/slider_force_loop.yaml). -->
<robot name="slider">
  <link name="base"/>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1000" velocity="10"/>
    <dynamics damping="20" friction="0"/>
  </joint>
</robot>
