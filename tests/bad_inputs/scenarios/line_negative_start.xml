<!-- bad input: a line starting before t = 0 -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><line from="0 0 1" to="1 0 1" start="-1"/></reference>
</scenario>
