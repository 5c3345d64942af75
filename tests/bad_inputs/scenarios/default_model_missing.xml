<!-- bad input: no <model>, and the default ../models/scene.xml does not exist next to this file -->
<scenario name="bad">
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
