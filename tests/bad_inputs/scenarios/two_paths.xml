<!-- bad input: two path elements -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference>
    <setpoint position="0 0 1"/>
    <circle radius="1"/>
  </reference>
</scenario>
