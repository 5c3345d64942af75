<!-- A push the vehicle cannot reject: 10 N sideways for 1 s, against the about 2.7 N of
     lateral force that 17 deg frame tilts give. Reported as a loss of control (position error
     beyond 1 m), not a crash of the program; the vehicle stays upright, level and flies back. -->
<scenario name="push_beyond_limits" description="10 N sideways push for 1 s: loss of control reported">
  <simulation duration="18" timestep="0.001" trace_rate="100" settle_time="0"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
  </reference>
  <push start="2" duration="1" force="0 10 0"/>
  <expect metric="lost_control" min="1"/>
  <expect metric="roll_pitch_max_deg" max="5"/>
  <expect metric="max_frame_tilt_deg" max="20.5"/>
  <!-- Imperfect: 0.116 m (measured on MuJoCo 4.0.1): the centre-of-mass offset costs tilt margin during the recovery. -->
  <expect metric="final_position_error_m" max="0.05" max_imperfect="0.25"/>
</scenario>
