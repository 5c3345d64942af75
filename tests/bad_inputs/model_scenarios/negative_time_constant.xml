<!-- The hover scenario on the broken model models/negative_time_constant.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_negative_time_constant">
  <model file="../models/negative_time_constant.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
