<!-- bad input: a waypoint list with no waypoint -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference><waypoints/></reference>
</scenario>
