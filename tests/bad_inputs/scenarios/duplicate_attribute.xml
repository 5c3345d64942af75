<!-- bad input: an attribute given twice -->
<scenario name="a" name="b">
  <model file="../../../models/scene.xml"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
