<!-- bad input: a gain name that does not exist -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller>
    <gain name="body.kp_position.w" value="1"/>
  </controller>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
