<!-- bad input: a vector of two numbers -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <initial position="1 2"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
