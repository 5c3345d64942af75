<!-- bad input: attitude key times decreasing -->
<scenario name="bad">
  <model file="../../../models/scene.xml"/>
  <reference>
    <setpoint position="0 0 1"/>
    <attitude>
      <key t="5" pitch="10"/>
      <key t="1" pitch="0"/>
    </attitude>
  </reference>
</scenario>
