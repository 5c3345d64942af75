<!-- Issue 8, task 1: steady hover at 1.5 m (power measured from 4 s to 12 s). -->
<scenario name="eff_hover" description="Efficiency task: steady hover">
  <model file="../../models/scene.xml"/>
  <simulation duration="12" timestep="0.001" trace_rate="100" settle_time="4"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
  </reference>
  <expect metric="position_max_m" max="0.005"/>
</scenario>
