<!-- bad input: a boolean spelled yes -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <initial on_ground="yes"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
