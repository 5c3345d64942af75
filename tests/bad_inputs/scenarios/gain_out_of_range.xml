<!-- bad input: a gain above 1e5 -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller>
    <gain name="body.kp_position.x" value="2e5"/>
  </controller>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
