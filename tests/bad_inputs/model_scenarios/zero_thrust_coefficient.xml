<!-- The hover scenario on the broken model models/zero_thrust_coefficient.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_zero_thrust_coefficient">
  <model file="../models/zero_thrust_coefficient.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
