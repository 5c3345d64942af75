<!-- bad input: settle time not below the duration -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="10" settle_time="10"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
