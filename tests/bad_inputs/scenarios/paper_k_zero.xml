<!-- bad input: zero paper mixer coefficient -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <controller mixer="paper" paper_k="0"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
