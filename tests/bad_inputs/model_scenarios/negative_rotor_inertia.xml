<!-- The hover scenario on the broken model models/negative_rotor_inertia.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_negative_rotor_inertia">
  <model file="../models/negative_rotor_inertia.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
