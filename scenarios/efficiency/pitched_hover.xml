<!-- Issue 8, task 3: hover at a point with the fuselage pitched 10 deg (reached at 2.5 s;
     power measured from 5 s to 12 s). -->
<scenario name="eff_pitched_hover" description="Efficiency task: hover with the fuselage pitched 10 deg">
  <model file="../../models/scene.xml"/>
  <simulation duration="12" timestep="0.001" trace_rate="100" settle_time="5"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
    <attitude>
      <key t="0.5" roll="0" pitch="0" yaw="0"/>
      <key t="2.5" roll="0" pitch="10" yaw="0"/>
    </attitude>
  </reference>
  <expect metric="position_max_m" max="0.005"/>
</scenario>
