<!-- bad input: 3.6e8 physics steps -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="3600" timestep="1e-5"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
