<mujoco model="composite-gymnast-handstand">
  <!-- Composite control catching the GRM-I gymnast (paper 1, Table 1) in the handstand, a use
       paper 2 does not show. Gymnast convention: q1 = 0 hangs, the handstand is q1 = -pi
       (ChainInfo::top_angle), which the law takes as its upright reference; q1 is compared
       with it modulo 2 pi, so a start near +pi is caught as well. Start 0.1 rad off the
       handstand in every joint. Gains: the linearised loop depends on K1/d11 only, and
       d11 = 78.7 kg m^2 here against 5 for the Acrobot, so K1 = 3000 gives the Acrobot's
       K1/d11 of about 40 (K1 = 200 leaves a pole near -0.02/s). The centre joint is the hip
       (q3; the shoulder, q2, gets the slow loop v2 = -2 q2 - 3 qd2): with a 300 N m limit
       per joint the hip centre converges, the shoulder centre does not. Theta = 2.5 (faster
       p loop, smaller peaks than 3). -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.041592653589793 0.1 0.1" qvel="0 0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="3000 6 12 8"/>
    <numeric name="composite.theta" data="2.5"/>
    <numeric name="composite.center_joint" data="2"/>
    <numeric name="composite.k_slow" data="2 3"/>
    <numeric name="composite.u_max" data="300"/>
    <numeric name="section.level" data="0"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
