<!-- The hover scenario on the broken model models/top_rotor_clockwise.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_top_rotor_clockwise">
  <model file="../models/top_rotor_clockwise.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
