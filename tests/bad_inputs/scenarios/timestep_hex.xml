<!-- bad input: a hexadecimal number -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation timestep="0x1p-10"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
