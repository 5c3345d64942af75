<!-- bad input: the same gain twice -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller>
    <gain name="body.max_rate" value="2"/>
    <gain name="body.max_rate" value="3"/>
  </controller>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
