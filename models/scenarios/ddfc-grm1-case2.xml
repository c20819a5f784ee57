<mujoco model="ddfc-grm1-case2">
  <!-- Paper 1, Table 2 case II: DDFC on GRM-I from (-pi, 0.05, 0.05, 0.863, 19.292, -18.25),
       poles (0.2 +/- 0.05i, 0.25 +/- 0.05i, 0.3 +/- 0.05i), mu = -1, epsilon = 5, tau = 5 ms,
       design orbit eq. (38) II (qd1 = 0.763).
       Documented changes: "radial" gains (open-loop multipliers moved to modulus 0.9)
       instead of Table 2's poles, and epsilon = 1 instead of 5. Table 2's poles (near 0.25)
       ask for max|K| = 575 against 77 on a map whose Jacobian has entries ~7 (non-normal):
       the torque peaks at 4e4 N m and the law is thrown out within a few revolutions. mu = -1 is kept, but in the corrected
       design mu does not change the law (controllers/ddfc.h). See README, "DDFC results". -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.05 0.05" qvel="0.863 19.292 -18.25"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <text name="ddfc.gains" data="radial"/>
    <numeric name="ddfc.radius" data="0.9"/>
    <numeric name="ddfc.poles" data="0.2 0.05 0.2 -0.05 0.25 0.05 0.25 -0.05 0.3 0.05 0.3 -0.05"/>
    <numeric name="ddfc.mu" data="-1"/>
    <numeric name="ddfc.epsilon" data="1"/>
    <numeric name="ddfc.tau" data="0.005"/>
    <numeric name="ddfc.orbit_qd1" data="0.763"/>
    <numeric name="ddfc.orbit_guess" data="18.886 -17.648"/>
    <numeric name="run.duration" data="200"/>
  </custom>
</mujoco>
