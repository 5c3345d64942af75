<!-- bad input: a zero thrust-coefficient scale -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <imperfections C_L_scale="1 1 0 1 1 1"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
