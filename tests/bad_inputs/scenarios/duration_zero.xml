<!-- bad input: zero duration -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
