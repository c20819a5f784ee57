<?xml version="1.0"?>
<!-- A two-link pendulum written as robotics packages write URDF (Drake's acrobot is of this
     kind): continuous joints about y, inertials only (no visual or collision geometry), and a
     <transmission> on the elbow, which MuJoCo does not read. Link: m = 1 kg, l = 1 m, centre
     of mass at 0.5 m, I = 0.083 kg m^2 about the hinge axis. gymsim gives the elbow a motor. -->
<robot name="two_link">
  <link name="stand"/>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.083" ixy="0" ixz="0" iyy="0.083" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.083" ixy="0" ixz="0" iyy="0.083" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="stand"/>
    <child link="arm"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 -1"/>
    <axis xyz="0 1 0"/>
  </joint>
  <transmission type="SimpleTransmission" name="elbow_trans">
    <actuator name="elbow"/>
    <joint name="elbow"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
