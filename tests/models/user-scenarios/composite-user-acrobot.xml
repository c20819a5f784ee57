<mujoco model="composite-user-acrobot">
  <!-- Composite control (paper 2, eq. 33) of the hand-written acrobot in
       ../user-acrobot/acrobot.xml, included from this other folder: its own includes are relative
       to it. A small start, since its motor gives at most 2 N m. -->
  <include file="../user-acrobot/acrobot.xml"/>
  <keyframe>
    <key name="initial" qpos="0.02 -0.03" qvel="0 0"/>
  </keyframe>
  <custom>
    <text name="controller" data="composite"/>
    <numeric name="composite.k" data="200 6 12 8"/>
    <numeric name="composite.theta" data="3.0"/>
    <numeric name="section.level" data="3.141592653589793"/>
    <numeric name="run.duration" data="60"/>
  </custom>
</mujoco>
