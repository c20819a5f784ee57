<mujoco model="ddfc-grm2-fast">
  <!-- Paper 1, sec. 5.2 and Table 4's start and robot (GRM-II), DDFC made to capture faster
       within 100 N m (docs/ddfc.md, "Fast capture within 100 N m"). Changes from ddfc-grm2.xml:
       pulses of 10 ms instead of 5 ms, u_max = 100 N m, poles 0.7 +/- 0.1i and 0.72 +/- 0.1i
       instead of Table 4's 0.81-0.85 +/- 0.1i (the same small rotation per revolution, a faster
       decay, and smaller gains: max |K| 76 against 297 with 10 ms pulses), epsilon 1 instead
       of 1.5, and a gain schedule: once |x(k) - x(k-1)| < 0.01, the open-loop multipliers
       moved radially to 0.6 on the design orbit. The law stays delayed feedback on
       x(k) - x(k-1). Measured over 100 random starts (scripts/ddfc-fast-capture.sh): every one
       converges, median 51.2 s against 91.8 s for ddfc-grm2.xml with the same torque limit. -->
  <include file="../gymnast-grm2.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.1 0.1" qvel="4.225 9.30 -6.29"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <numeric name="ddfc.poles" data="0.7 0.1 0.7 -0.1 0.72 0.1 0.72 -0.1"/>
    <numeric name="ddfc.mu" data="1"/>
    <numeric name="ddfc.epsilon" data="1"/>
    <numeric name="ddfc.tau" data="0.01"/>
    <numeric name="ddfc.u_max" data="100"/>
    <numeric name="ddfc.fast_radius" data="0.6"/>
    <numeric name="ddfc.fast_below" data="0.01"/>
    <numeric name="ddfc.fast_leave" data="0.05"/>
    <numeric name="ddfc.fast_redesign" data="0"/>
    <numeric name="ddfc.orbit_qd1" data="4.525"/>
    <numeric name="ddfc.orbit_guess" data="8.846 -6.791"/>
    <numeric name="run.duration" data="120"/>
  </custom>
</mujoco>
