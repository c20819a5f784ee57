<!-- A hand-written acrobot in the style of MuJoCo's control suites (gymsim's test model, written
     for gymsim): hinge axis +y, q = 0 upright, the pivot 2 m above a floor, two 1 kg, 1 m
     capsule links (inertia from the geoms), damping 0.05 on both joints, one motor on the elbow
     with gear 2 and ctrlrange +-1 (so +-2 N m), a 10 ms RK4 step, the constraint solver off.
     Its materials, sky and visual settings are included from common/, relative to this file. -->
<mujoco model="user-acrobot">
  <include file="./common/visual.xml"/>
  <include file="./common/skybox.xml"/>
  <include file="./common/materials.xml"/>
  <option timestep="0.01" integrator="RK4">
    <flag constraint="disable"/>
  </option>
  <default>
    <joint type="hinge" axis="0 1 0" damping="0.05"/>
    <geom type="capsule" size="0.05" material="self"/>
    <motor gear="2" ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <light name="light" pos="0 -3 6" dir="0 0.4 -1"/>
    <geom name="floor" type="plane" size="3 3 0.2" material="grid"/>
    <body name="upper_arm" pos="0 0 2">
      <joint name="shoulder"/>
      <geom name="upper_arm" fromto="0 0 0 0 0 1" mass="1"/>
      <body name="lower_arm" pos="0 0 1">
        <joint name="elbow"/>
        <geom name="lower_arm" fromto="0 0 0 0 0 1" mass="1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="elbow" joint="elbow"/>
  </actuator>
</mujoco>
