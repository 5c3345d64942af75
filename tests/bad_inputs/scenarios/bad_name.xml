<!-- bad input: name with capitals and a space -->
<scenario name="Paper Circle">
  <model file="../../../models/scene.xml"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
