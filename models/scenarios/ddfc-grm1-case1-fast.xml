<mujoco model="ddfc-grm1-case1-fast">
  <!-- Paper 1, Table 2 case I's start and robot, DDFC made to capture fast within 100 N m
       (docs/ddfc.md, "Fast capture within 100 N m"). Changes from ddfc-grm1-case1.xml:
       pulses of 10 ms instead of 5 ms (twice the impulse within the same torque limit), the
       multipliers moved radially to 0.6 instead of 0.8 (faster decay per revolution), the
       design orbit at qd1 = 6.7 (near the start's energy) instead of eq. (38)'s 7.483,
       epsilon 2.25 instead of 2, u_max = 100 N m, and a gain schedule: once
       |x(k) - x(k-1)| < 0.05, gains placing the multipliers at 0.1, designed on the orbit of
       the family through the state where they take over. The law stays delayed feedback on
       x(k) - x(k-1). Measured over 100 random starts (scripts/ddfc-fast-capture.sh): every
       one converges, median 29.2 s against 110 s for ddfc-grm1-case1.xml with the same
       torque limit. -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.1 0.2" qvel="6.683 0.222 3.183"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <text name="ddfc.gains" data="radial"/>
    <numeric name="ddfc.radius" data="0.6"/>
    <numeric name="ddfc.mu" data="1"/>
    <numeric name="ddfc.epsilon" data="2.25"/>
    <numeric name="ddfc.tau" data="0.01"/>
    <numeric name="ddfc.u_max" data="100"/>
    <numeric name="ddfc.fast_radius" data="0.1"/>
    <numeric name="ddfc.fast_below" data="0.05"/>
    <numeric name="ddfc.fast_leave" data="0.2"/>
    <numeric name="ddfc.fast_redesign" data="1"/>
    <numeric name="ddfc.orbit_qd1" data="6.7"/>
    <numeric name="ddfc.orbit_guess" data="-0.383 4.425"/>
    <numeric name="run.duration" data="120"/>
  </custom>
</mujoco>
