<!-- bad input: a reference with only an attitude schedule -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><attitude><key t="0"/></attitude></reference>
</scenario>
