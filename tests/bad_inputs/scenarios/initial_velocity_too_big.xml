<!-- bad input: initial speed beyond 50 m/s -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <initial velocity="0 60 0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
