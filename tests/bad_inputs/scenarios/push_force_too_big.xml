<!-- bad input: a 150 N push -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <push start="1" duration="0.5" force="150 0 0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
