<!-- Payload: the vehicle's mass (all bodies, with their inertia) scaled by 0.8 .. 1.2 while the
     controller keeps its nominal 0.8 kg model. The paper circle's expectations apply, with the
     limits of the imperfect vehicle. At 1.2 the hover thrust is 9.4 N of 15.6 N available. -->
<sweep name="mass_payload" scenario="../paper_circle.xml" mode="grid">
  <param name="vehicle.mass_scale" values="0.8 0.9 1.0 1.1 1.2"/>
</sweep>
