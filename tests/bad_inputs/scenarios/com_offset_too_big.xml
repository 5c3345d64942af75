<!-- bad input: a 20 cm centre-of-mass offset -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <imperfections com_offset="0.2 0 0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
