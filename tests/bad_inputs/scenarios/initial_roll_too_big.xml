<!-- bad input: initial roll beyond 90 deg -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <initial attitude="95 0 0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
