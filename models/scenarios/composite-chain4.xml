<mujoco model="composite-chain4">
  <!-- Paper 2, Fig. 10: composite control of the 4-link chain (models/chain4.xml: four
       uniform rods, our choice; the paper gives no numbers) with the centre joint between
       the first and second link (composite.center_joint = 1: q2 carries w, eq. 51), slow
       loops v_i = -2 q_i - 3 qd_i on q3 and q4 (Theorem 2), K = (200, 6, 12, 8), Theta = 3.
       Start 0.1 rad off upright in every joint, the first link leaning one way and the
       others bent back: (0.1, -0.1, -0.1, -0.1). From the curled start (0.1, 0.1, 0.1, 0.1)
       this centre joint does not work: at fixed p the balanced posture lies about 2.5 rad
       away in q2, and the way there crosses h_c = 0 (the run stops there at t = 0.3 s;
       README, "Composite control"). composite-chain4-hip.xml takes that start. The Poincare
       section is put at the hanging angle, never reached, so the 1 kHz sample grid stays
       exact. -->
  <include file="../chain4.xml"/>
  <keyframe>
    <key name="initial" qpos="0.1 -0.1 -0.1 -0.1" qvel="0 0 0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <numeric name="composite.center_joint" data="1"/>
    <numeric name="composite.k_slow" data="2 3"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
