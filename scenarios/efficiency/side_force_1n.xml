<!-- Issue 8, task 6: hold a steady 1 N sideways force at level attitude (task 5 asks 2 N,
     beyond what the fixed-tilt hexarotors can hold level with these rotors; 1 N is within
     every fully actuated vehicle's capacity, so their power can be compared). The wall's
     reaction as an applied force (+y, xfrc_applied at the centre of mass), built up by 0.25 N
     every 0.5 s from 1 s, 1 N from 2.5 s on; power measured from 5 s to 12 s. -->
<scenario name="eff_side_force_1n" description="Efficiency task: hold 1 N sideways at level attitude">
  <model file="../../models/scene.xml"/>
  <simulation duration="12" timestep="0.001" trace_rate="100" settle_time="5"/>
  <initial position="0 0 1.5"/>
  <reference>
    <setpoint position="0 0 1.5"/>
  </reference>
  <push start="1" duration="11" force="0 0.25 0"/>
  <push start="1.5" duration="10.5" force="0 0.25 0"/>
  <push start="2" duration="10" force="0 0.25 0"/>
  <push start="2.5" duration="9.5" force="0 0.25 0"/>
  <expect metric="position_max_m" max="0.01"/>
  <expect metric="roll_pitch_max_deg" max="0.5"/>
</scenario>
