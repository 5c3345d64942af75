<!-- The hover scenario on the broken model models/not_a_vehicle.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_not_a_vehicle">
  <model file="../models/not_a_vehicle.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
