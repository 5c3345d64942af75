<!-- A valid MJCF without the vehicle: no body named fuselage. -->
<mujoco model="box">
  <worldbody>
    <body name="box" pos="0 0 1"><freejoint/><geom type="box" size="0.1 0.1 0.1"/></body>
  </worldbody>
</mujoco>
