<mujoco model="composite-acrobot">
  <!-- Paper 2, Fig. 7: composite control (eq. 33) of the point-mass Acrobot (Example 1,
       m = l = 1) from q(0) = (0.4, 2.0), qd(0) = 0 to upright, K = (200, 6, 12, 8),
       Theta = 3.0 (Fig. 7b; --set composite.theta=2.8 or 3.2 for Fig. 7a, 7c). The law is
       sampled every 1 ms step and held over it (zero-order hold). The Poincare section is
       put at the hanging angle, which the run never reaches, so that no located crossing
       shortens a step and the 1 kHz sample grid stays exact. -->
  <include file="../acrobot.xml"/>
  <keyframe>
    <key name="initial" qpos="0.4 2.0" qvel="0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <numeric name="composite.center_joint" data="1"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
