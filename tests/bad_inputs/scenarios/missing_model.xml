<!-- bad input: the model file does not exist -->
<scenario name="bad">
  <model file="no_such_model.xml"/>
  <reference><setpoint position="0 0 1"/></reference>
</scenario>
