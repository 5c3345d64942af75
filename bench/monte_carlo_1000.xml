<!-- Issue 7's Monte Carlo case: scenarios/sweeps/robustness.xml at user scale, 1000 seeded
     random samples of mass, centre of mass, rotor coefficients, motor time constants and
     initial attitude on the paper circle (imperfect limits). scripts/bench.sh flies it with
     dualhex-sim batch -j 2 and reports the wall time and runs per minute. -->
<sweep name="monte_carlo_1000" scenario="../scenarios/paper_circle.xml" mode="random" seed="2026" samples="1000">
  <param name="vehicle.mass_scale" min="0.9" max="1.1"/>
  <param name="vehicle.com_offset_x" min="-0.005" max="0.005"/>
  <param name="vehicle.com_offset_y" min="-0.005" max="0.005"/>
  <param name="vehicle.C_L_scale" min="0.97" max="1.03"/>
  <param name="vehicle.motor_tau_scale" min="0.8" max="1.2"/>
  <param name="initial.roll_deg" min="-2" max="2"/>
  <param name="initial.pitch_deg" min="-2" max="2"/>
</sweep>
