<!-- A fuselage without its tilting frames. -->
<mujoco model="no_frames">
  <size nuserdata="512"/>
  <worldbody>
    <body name="fuselage" pos="0 0 1"><freejoint/><geom type="box" size="0.1 0.1 0.1" mass="0.8"/></body>
  </worldbody>
</mujoco>
