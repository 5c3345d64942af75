<!-- Yaw by the counter-rotation of the frames: 180 deg in 3 s in place (quintic, peak
     2 rad/s^2). Issue 3: position error <= 10 mm. -->
<scenario name="yaw_turn" description="180 deg of yaw in 3 s in place">
  <simulation duration="7" timestep="0.001" trace_rate="100" settle_time="0"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
    <attitude>
      <key t="1" roll="0" pitch="0" yaw="0"/>
      <key t="4" roll="0" pitch="0" yaw="180"/>
    </attitude>
  </reference>
  <expect metric="position_max_m" max="0.010"/>
  <expect metric="final_position_error_m" max="0.002"/>
  <expect metric="yaw_max_deg" max="5"/>
</scenario>
