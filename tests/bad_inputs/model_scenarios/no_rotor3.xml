<!-- The hover scenario on the broken model models/no_rotor3.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_no_rotor3">
  <model file="../models/no_rotor3.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
