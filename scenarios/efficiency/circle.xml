<!-- Issue 8, task 2: the paper's circle (section V), from the ground, fuselage level; power
     measured over the last two laps (10 s to 30 s). -->
<scenario name="eff_circle" description="Efficiency task: the paper circle">
  <model file="../../models/scene.xml"/>
  <simulation duration="30" timestep="0.001" trace_rate="100" settle_time="10"/>
  <initial position="1.3 3.5 0" attitude="1 -1 0" on_ground="true"/>
  <reference>
    <circle center="2.3 3.5 1.5" radius="1" period="10" phase="0"/>
  </reference>
  <expect metric="position_rms_m" max="0.01"/>
</scenario>
