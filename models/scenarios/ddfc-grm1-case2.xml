<mujoco model="ddfc-grm1-case2">
  <!-- Paper 1, Table 2 case II: DDFC on GRM-I from (-pi, 0.05, 0.05, 0.863, 19.292, -18.25),
       poles (0.2 +/- 0.05i, 0.25 +/- 0.05i, 0.3 +/- 0.05i), mu = -1, epsilon = 5, tau = 5 ms,
       design orbit eq. (38) II (qd1 = 0.763). -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.05 0.05" qvel="0.863 19.292 -18.25"/>
  </keyframe>
  <custom>
    <text name="controller" data="ddfc"/>
    <text name="ddfc.design" data="projected"/>
    <numeric name="ddfc.poles" data="0.2 0.05 0.2 -0.05 0.25 0.05 0.25 -0.05 0.3 0.05 0.3 -0.05"/>
    <numeric name="ddfc.mu" data="-1"/>
    <numeric name="ddfc.epsilon" data="5"/>
    <numeric name="ddfc.tau" data="0.005"/>
    <numeric name="ddfc.orbit_qd1" data="0.763"/>
    <numeric name="ddfc.orbit_guess" data="18.886 -17.648"/>
    <numeric name="run.duration" data="200"/>
  </custom>
</mujoco>
