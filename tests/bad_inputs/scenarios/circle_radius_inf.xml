<!-- bad input: infinite circle radius -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><circle radius="inf"/></reference>
</scenario>
