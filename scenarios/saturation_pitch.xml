<!-- A requested attitude beyond what 20 deg frames can hold (pitch 35 deg while hovering).
     The reference is clamped to the feasible envelope (15 deg) and reported; the flight stays
     controlled with bounded error and the hinges off their stops. -->
<scenario name="saturation_pitch" description="Pitch 35 deg requested: clamped cleanly">
  <simulation duration="8" timestep="0.001" trace_rate="100" settle_time="3"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
    <attitude>
      <key t="0.5" roll="0" pitch="0" yaw="0"/>
      <key t="2.5" roll="0" pitch="35" yaw="0"/>
    </attitude>
  </reference>
  <expect metric="attitude_ref_clamped_fraction" min="0.99"/>
  <expect metric="position_max_m" max="0.005"/>
  <expect metric="attitude_max_deg" min="19.5" max="20.5"/>
  <expect metric="max_frame_tilt_deg" max="20"/>
  <expect metric="hinge_limit_time_s" max="0"/>
</scenario>
