<!-- The hover scenario on the broken model models/empty_config_value.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_empty_config_value">
  <model file="../models/empty_config_value.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
