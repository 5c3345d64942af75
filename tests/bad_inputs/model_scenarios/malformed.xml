<!-- The hover scenario on the broken model models/malformed.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_malformed">
  <model file="../models/malformed.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
