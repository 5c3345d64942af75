<!-- Issue 8, task 4: level translation, 2 m sideways and back (quintic, 3 s each way, peak
     1.33 m/s^2), fuselage level; power measured over both moves (1 s to 8 s). -->
<scenario name="eff_level_translation" description="Efficiency task: level translation, 2 m out and back">
  <model file="../../models/scene.xml"/>
  <simulation duration="8" timestep="0.001" trace_rate="100" settle_time="1"/>
  <initial position="0 0 1.5"/>
  <reference>
    <waypoints>
      <waypoint t="0" position="0 0 1.5"/>
      <waypoint t="1" position="0 0 1.5"/>
      <waypoint t="4" position="0 2 1.5"/>
      <waypoint t="4.5" position="0 2 1.5"/>
      <waypoint t="7.5" position="0 0 1.5"/>
      <waypoint t="8" position="0 0 1.5"/>
    </waypoints>
  </reference>
  <expect metric="roll_pitch_max_deg" max="0.5"/>
</scenario>
