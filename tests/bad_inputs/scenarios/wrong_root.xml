<!-- bad input: root element is not <scenario> -->
<simulation duration="5"/>
