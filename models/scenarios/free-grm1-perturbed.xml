<mujoco model="free-grm1-perturbed">
  <!-- Paper 1, Fig. 2b: GRM-I without control from the perturbed initial
       condition (-pi, 0.1, 0.2, 6.683, 0.222, 3.183) (also Table 2's case I start).
       The motion is chaotic. -->
  <include file="../gymnast-grm1.xml"/>
  <keyframe>
    <key name="initial" qpos="-3.141592653589793 0.1 0.2" qvel="6.683 0.222 3.183"/>
  </keyframe>
  <custom>
    <text name="controller" data="none"/>
    <numeric name="run.duration" data="100"/>
  </custom>
</mujoco>
