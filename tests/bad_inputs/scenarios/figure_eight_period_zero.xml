<!-- bad input: zero period -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><figure_eight period="0"/></reference>
</scenario>
