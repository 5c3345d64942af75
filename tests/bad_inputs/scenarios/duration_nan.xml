<!-- bad input: NaN duration -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="nan"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
