<!-- A small gain grid around the defaults: position P gain (x and y together are two
     parameters here) times the velocity-loop P gain, on the paper circle. -->
<sweep name="gains" scenario="../paper_circle.xml" mode="grid">
  <param name="gain.body.kp_position.x" values="2 3 4"/>
  <param name="gain.body.velocity_xy.kp" values="6 8 10"/>
</sweep>
