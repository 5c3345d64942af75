<!-- bad input: an attribute the format does not have -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="5" speed="2"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
