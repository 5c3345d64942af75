<!-- bad input: unknown vehicle variant -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <vehicle variant="broken"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
