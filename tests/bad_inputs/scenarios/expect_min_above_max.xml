<!-- bad input: min above max -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <expect metric="position_rms_m" min="2" max="1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
