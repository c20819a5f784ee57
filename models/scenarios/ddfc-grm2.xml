<mujoco model="ddfc-grm2">
  <!-- Paper 1, sec. 5.2 and Table 4: DDFC on GRM-II from (-pi, 0.1, 0.1, 4.225, 9.30, -6.29),
       poles (0.81 +/- 0.1i, 0.83 +/- 0.1i, 0.85 +/- 0.1i), mu = 1, epsilon = 1.5, tau = 5 ms.
       The design orbit is found by shooting at qd1 = 4.525 (the paper's design point). The
       projected design places the first four poles on the family-free 4-dimensional part
       (plugins/control/ddfc_design.h); ddfc.design=paper selects eq. (27)/(37) as printed. -->
  <include file="../gymnast-grm2.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.1 0.1" qvel="4.225 9.30 -6.29"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <numeric name="ddfc.poles" data="0.81 0.1 0.81 -0.1 0.83 0.1 0.83 -0.1 0.85 0.1 0.85 -0.1"/>
    <numeric name="ddfc.mu" data="1"/>
    <numeric name="ddfc.epsilon" data="1.5"/>
    <numeric name="ddfc.tau" data="0.005"/>
    <numeric name="ddfc.orbit_qd1" data="4.525"/>
    <numeric name="ddfc.orbit_guess" data="8.846 -6.791"/>
    <numeric name="run.duration" data="120"/>
  </custom>
</mujoco>
