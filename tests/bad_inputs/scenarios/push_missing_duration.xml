<!-- bad input: a push without a duration -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <push start="1" force="1 0 0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
