<!-- bad input: unclosed element -->
<scenario name="bad">
  <simulation duration="5">
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
