<!-- bad input: an expectation with neither max nor min -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <expect metric="position_rms_m" max_imperfect="0.01"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
