<mujoco model="free-grm1-case1">
  <!-- Paper 1 (Liu, Yan, Yamaura 2014), Fig. 2a: GRM-I without control from the
       periodic giant swing's initial condition found by shooting, eq. (38) case I:
       (q1, q2, q3, qd1, qd2, qd3) = (-pi, 0, 0, 7.483, -0.278, 4.383).
       The robot returns to the handstand after T ~ 0.70 s close to where it
       started; the printed values are rounded, so the orbit drifts slowly. -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0 0" qvel="7.483 -0.278 4.383"/>
  </keyframe>
  <custom>
    <text name="controller" data="none"/>
    <numeric name="run.duration" data="20"/>
  </custom>
</mujoco>
