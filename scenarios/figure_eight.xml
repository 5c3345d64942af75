<!-- A figure eight (lemniscate of Gerono) of 1 m half-width at 1.5 m, one lap in 12 s, with
     the fuselage level: translation without attitude change, in every direction. -->
<scenario name="figure_eight" description="Figure eight, 2 m x 1 m, 12 s per lap, level fuselage">
  <simulation duration="26" timestep="0.001" trace_rate="100" settle_time="2"/>
  <initial position="0 0 1.5"/>
  <reference>
    <figure_eight center="0 0 1.5" size="1" period="12"/>
  </reference>
  <expect metric="position_rms_m" max="0.002" max_imperfect="0.005"/>
  <expect metric="roll_pitch_max_deg" max="0.1" max_imperfect="0.5"/>
  <expect metric="hinge_limit_time_s" max="0"/>
</scenario>
