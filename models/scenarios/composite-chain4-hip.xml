<mujoco model="composite-chain4-hip">
  <!-- Paper 2, Fig. 11: the 4-link chain of composite-chain4.xml with the centre joint
       between the second and third link (composite.center_joint = 2: q3, the "hips" of a
       walking biped, carries w; the slow loops v_i = -2 q_i - 3 qd_i act on q2 and q4).
       Start 0.1 rad off upright in every joint, all the same way (curled). -->
  <include file="../chain4.xml"/>
  <keyframe>
    <key name="initial" qpos="0.1 0.1 0.1 0.1" qvel="0 0 0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <numeric name="composite.center_joint" data="2"/>
    <numeric name="composite.k_slow" data="2 3"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
