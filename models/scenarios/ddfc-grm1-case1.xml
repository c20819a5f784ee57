<mujoco model="ddfc-grm1-case1">
  <!-- Paper 1, Table 2 case I: DDFC on GRM-I from (-pi, 0.1, 0.2, 6.683, 0.222, 3.183),
       poles (0.88 +/- 0.1i, 0.89 +/- 0.1i, 0.9 +/- 0.1i), mu = 1, epsilon = 2, tau = 5 ms,
       design orbit eq. (38) I (qd1 = 7.483).
       Documented change: gains are "radial" (the open-loop multipliers of the projected
       map moved to modulus 0.8) instead of Table 2's poles. With Table 2's poles (first four,
       --set ddfc.gains=poles) max|K| is 6077 against 708, the torque peaks at 8.8e3 N m and
       the run escapes to another motion, from Table 2's start and from 0.01 off the orbit
       alike: those poles sit far from the open-loop multipliers (-0.066 +/- 0.998i among
       them). See README, "DDFC results". -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.1 0.2" qvel="6.683 0.222 3.183"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <text name="ddfc.gains" data="radial"/>
    <numeric name="ddfc.radius" data="0.8"/>
    <numeric name="ddfc.poles" data="0.88 0.1 0.88 -0.1 0.89 0.1 0.89 -0.1 0.9 0.1 0.9 -0.1"/>
    <numeric name="ddfc.mu" data="1"/>
    <numeric name="ddfc.epsilon" data="2"/>
    <numeric name="ddfc.tau" data="0.005"/>
    <numeric name="ddfc.orbit_qd1" data="7.483"/>
    <numeric name="ddfc.orbit_guess" data="-0.278 4.383"/>
    <numeric name="run.duration" data="200"/>
  </custom>
</mujoco>
