<!-- bad input: trailing junk after a number -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation trace_rate="100Hz"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
