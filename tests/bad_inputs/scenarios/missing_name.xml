<!-- bad input: no name attribute -->
<scenario description="no name">
  <model file="../../../models/scene.xml"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
