<mujoco model="ddfc-grm1-case2-fast">
  <!-- Paper 1, Table 2 case II's start and robot, DDFC made to capture more starts within
       100 N m (docs/ddfc.md, "Fast capture within 100 N m"). Changes from ddfc-grm1-case2.xml:
       pulses of 10 ms instead of 5 ms (the same multipliers with half the gains: max |K| 40
       against 77), epsilon 2 instead of 1 (the law engages on more of the chaotic wandering),
       u_max = 100 N m, and a gain schedule: once |x(k) - x(k-1)| < 0.003, the open-loop
       multipliers moved radially to 0.8 on the design orbit. The law stays delayed feedback
       on x(k) - x(k-1). Measured over 100 random starts (scripts/ddfc-fast-capture.sh): 85
       converge within 300 s (35 with ddfc-grm1-case2.xml and the same torque limit), median
       131 s; not every start, see docs/ddfc.md. -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.05 0.05" qvel="0.863 19.292 -18.25"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <text name="ddfc.gains" data="radial"/>
    <numeric name="ddfc.radius" data="0.9"/>
    <numeric name="ddfc.mu" data="-1"/>
    <numeric name="ddfc.epsilon" data="2"/>
    <numeric name="ddfc.tau" data="0.01"/>
    <numeric name="ddfc.u_max" data="100"/>
    <numeric name="ddfc.fast_radius" data="0.8"/>
    <numeric name="ddfc.fast_below" data="0.003"/>
    <numeric name="ddfc.fast_leave" data="0.01"/>
    <numeric name="ddfc.fast_redesign" data="0"/>
    <numeric name="ddfc.orbit_qd1" data="0.763"/>
    <numeric name="ddfc.orbit_guess" data="18.886 -17.648"/>
    <numeric name="run.duration" data="300"/>
  </custom>
</mujoco>
