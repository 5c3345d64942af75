<!-- Issue 8, task 5: hold a steady 2 N sideways force at level attitude, as when pushing
     against a wall: the wall's reaction modelled as a constant 2 N applied force (+y, through
     xfrc_applied at the centre of mass), built up as a wall contact would be: 0.5 N more every
     0.5 s from 1 s, 2 N from 2.5 s on; power measured from 5 s to 12 s. -->
<scenario name="eff_side_force" description="Efficiency task: hold 2 N sideways at level attitude">
  <model file="../../models/scene.xml"/>
  <simulation duration="12" timestep="0.001" trace_rate="100" settle_time="5"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
  </reference>
  <push start="1" duration="11" force="0 0.5 0"/>
  <push start="1.5" duration="10.5" force="0 0.5 0"/>
  <push start="2" duration="10" force="0 0.5 0"/>
  <push start="2.5" duration="9.5" force="0 0.5 0"/>
  <expect metric="position_max_m" max="0.01"/>
  <expect metric="roll_pitch_max_deg" max="0.5"/>
</scenario>
