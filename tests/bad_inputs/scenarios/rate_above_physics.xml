<!-- bad input: a loop faster than the physics -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation timestep="0.002"/>
  <controller frame_rate="1000"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
