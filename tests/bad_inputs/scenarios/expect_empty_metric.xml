<!-- bad input: an empty metric name -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <expect metric="" max="1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
