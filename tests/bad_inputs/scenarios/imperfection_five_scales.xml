<!-- bad input: five scales instead of six -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <imperfections motor_tau_scale="1 1 1 1 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
