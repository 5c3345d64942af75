<!-- The hover scenario on the broken model models/no_bottom_pitch.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_no_bottom_pitch">
  <model file="../models/no_bottom_pitch.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
