<!-- bad input: zero circle radius -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><circle radius="0"/></reference>
</scenario>
