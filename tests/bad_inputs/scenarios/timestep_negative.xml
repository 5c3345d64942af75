<!-- bad input: negative timestep -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation timestep="-0.001"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
