<!-- bad input: a fractional number of correction passes -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller>
    <gain name="allocation.joint_correction_passes" value="1.5"/>
  </controller>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
