<!-- bad input: unknown mixer mode -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller mixer="magic"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
