<!-- bad input: waypoint times not strictly increasing -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference>
    <waypoints>
      <waypoint t="0" position="0 0 1"/>
      <waypoint t="2" position="1 0 1"/>
      <waypoint t="2" position="2 0 1"/>
    </waypoints>
  </reference>
</scenario>
