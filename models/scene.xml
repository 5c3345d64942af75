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

  <!-- "hover": airborne at 1 m, level, at rest, every rotor at hover speed
       (mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "hover"))).
       qpos: the fuselage (the composite centre of mass at zero tilt) at (0, 0, 1), identity
       attitude, the four frame hinges at 0; qvel 0. mpos: the reference ghost at the same
       point, so the internal controller holds it (mpos, mquat). act: the six rotor speeds,
       w = sqrt(m g / (6 C_L)) = sqrt(0.8 kg * 9.8 m/s^2 / (6 * 5.221570012628015e-7 N s^2))
         = 1581.9102984462302 rad/s
       (m: the three inertials of dualhex.xml, 0.60 + 0.10 + 0.10 kg; g: <option gravity>; C_L: the
       config key thrust_coefficient): each rotor lifts a sixth of the weight, 1.3067 N.
       ctrl: the ESC command that asks for that speed in external mode, u = w / omega_max
       = 1581.9102984462302 / 2231.4446622439714 = 0.7089175569585667 (internal mode ignores ctrl).
       A key holds no plugin_state: the plugin's own state (ESC integrators, delay lines,
       controller) starts from its reset (plugin/README.md). Test: tests/python/test_hover_key.py. -->
  <keyframe>
    <key name="hover" qpos="0 0 1  1 0 0 0  0 0 0 0" qvel="0 0 0 0 0 0 0 0 0 0"
         mpos="0 0 1" mquat="1 0 0 0"
         act="1581.9102984462302 1581.9102984462302 1581.9102984462302 1581.9102984462302 1581.9102984462302 1581.9102984462302"
         ctrl="0.7089175569585667 0.7089175569585667 0.7089175569585667 0.7089175569585667 0.7089175569585667 0.7089175569585667"/>
  </keyframe>
</mujoco>
