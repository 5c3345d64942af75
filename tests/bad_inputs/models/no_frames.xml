<!-- A fuselage without its tilting frames (the plugin is declared, the vehicle incomplete). -->
<mujoco model="no_frames">
  <extension><plugin plugin="dualhex.vehicle"><instance name="dualhex"/></plugin></extension>
  <worldbody>
    <body name="fuselage" pos="0 0 1"><freejoint/><geom type="box" size="0.1 0.1 0.1" mass="0.8"/></body>
  </worldbody>
</mujoco>
