<!-- The hover scenario on the broken model models/no_frames.xml: dualhex-sim must exit 2 naming it. -->
<scenario name="bad_model_no_frames">
  <model file="../models/no_frames.xml"/>
  <simulation duration="1"/>
  <initial position="0 0 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
