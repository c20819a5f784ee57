<mujoco model="composite-chain4-steps">
  <!-- Paper 2, Fig. 12: step-like changes of the target posture of the 4-link chain, centre
       joint q3 (hips), from upright. Three inverted targets (q2, q3, q4) = (0.2, -0.4, 0.2),
       (0.4, -0.8, 0.4), (0, 0, 0), each held 30 s (the last to the end); q1 of each is
       computed so that the centre of mass is straight above the pivot. -->
  <include file="../chain4.xml"/>
  <keyframe>
    <key name="initial" qpos="0 0 0 0" qvel="0 0 0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <numeric name="composite.center_joint" data="2"/>
    <numeric name="composite.k_slow" data="2 3"/>
    <numeric name="composite.targets" data="0.2 -0.4 0.2  0.4 -0.8 0.4  0 0 0"/>
    <numeric name="composite.hold" data="30"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="100"/>
  </custom>
</mujoco>
