<!-- bad input: no <reference> -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <simulation duration="5"/>
</scenario>
