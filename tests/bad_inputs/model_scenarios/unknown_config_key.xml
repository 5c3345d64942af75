<!-- The hover scenario on the broken model models/unknown_config_key.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_unknown_config_key">
  <model file="../models/unknown_config_key.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
