<mujoco model="composite-acrobot-singular">
  <!-- Paper 2, Fig. 6: the point-mass Acrobot from q(0) = (pi/2, 0), qd(0) = 0, both links
       horizontal. There the input gain of sigma''' = alpha tau + beta is exactly zero (every
       link lies on the horizontal through the pivot, so no joint motion moves the centre of
       mass sideways: dG1/dq = 0, sigma'' = 0 and alpha = -(dG1/dq) M^-1 B = 0), and eq. (51)
       cannot be solved for the torque. With composite.on_singular = stop the run stops at
       t = 0, reports singular: true with the time and state, and exits with status 3;
       --set composite.on_singular=saturate bounds |h_c| and the torques and goes on
       (README, "Composite control"). -->
  <include file="../acrobot.xml"/>
  <keyframe>
    <key name="initial" qpos="1.5707963267948966 0" qvel="0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <text name="composite.on_singular" data="stop"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
