<!-- Monte Carlo robustness: 20 seeded random samples of mass, centre of mass, rotor
     coefficients, motor time constants and initial attitude, on the paper circle (imperfect
     limits). The same seed reproduces the same samples. -->
<sweep name="robustness" scenario="../paper_circle.xml" mode="random" seed="2026" samples="20">
  <param name="vehicle.mass_scale" min="0.9" max="1.1"/>
  <param name="vehicle.com_offset_x" min="-0.005" max="0.005"/>
  <param name="vehicle.com_offset_y" min="-0.005" max="0.005"/>
  <param name="vehicle.C_L_scale" min="0.97" max="1.03"/>
  <param name="vehicle.motor_tau_scale" min="0.8" max="1.2"/>
  <param name="initial.roll_deg" min="-2" max="2"/>
  <param name="initial.pitch_deg" min="-2" max="2"/>
</sweep>
