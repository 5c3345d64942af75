<!-- bad input: text inside an element -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="5">fast</simulation>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
