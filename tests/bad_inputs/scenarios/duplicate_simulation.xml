<!-- bad input: two <simulation> elements -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="5"/>
  <simulation duration="6"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
