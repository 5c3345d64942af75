<!--
  dualhex_scene: the dual-frame hexacopter (dualhex.xml, which brings its mocap ghost of the
  reference pose, body "reference") on a floor, with lights and cameras. 1 ms Euler step
  (joint-limit figures in README.md are measured at this step).
-->
<mujoco model="dualhex_scene">
  <include file="dualhex.xml"/>

  <option timestep="0.001" gravity="0 0 -9.8" integrator="Euler"/>

  <visual>
    <global offwidth="1280" offheight="720" azimuth="135" elevation="-20"/>
    <quality shadowsize="4096" offsamples="4"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <map znear="0.01" zfar="100"/>
  </visual>

  <asset>
    <texture name="dualhex_grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.82 0.84 0.86" rgb2="0.62 0.65 0.68"/>
    <material name="dualhex_floor" texture="dualhex_grid" texrepeat="20 20" reflectance="0.1"/>
    <texture name="dualhex_sky" type="skybox" builtin="gradient" width="256" height="256"
             rgb1="0.6 0.75 0.9" rgb2="0.95 0.95 1"/>
  </asset>

  <worldbody>
    <light name="sun" directional="true" castshadow="true" pos="0 0 5" dir="-0.3 -0.2 -1"
           diffuse="0.7 0.7 0.7" specular="0.2 0.2 0.2"/>
    <!-- 20 m x 20 m floor at z = 0 (plane size = half extents). -->
    <geom name="floor" type="plane" size="10 10 0.1" material="dualhex_floor"
          contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001"/>

    <!-- Fixed cameras that turn to look at the vehicle. ("chase" rides on the fuselage
         in dualhex.xml, mode trackcom.) -->
    <camera name="top" mode="targetbodycom" target="fuselage" pos="0 0 6"/>
    <camera name="side" mode="targetbodycom" target="fuselage" pos="0 -4 1.0"/>
  </worldbody>
</mujoco>
