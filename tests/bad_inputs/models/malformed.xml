<mujoco model="broken">
  <worldbody>
    <body name="fuselage">
  </worldbody>
</mujoco>
