<!-- fixed_tilt_scene_30: fixed_tilt_hex_30.xml on the floor of scene.xml (written by scripts/make_rigid_hex_models.py). -->
<mujoco model="fixed_tilt_scene_30">
  <include file="fixed_tilt_hex_30.xml"/>
  <option timestep="0.001" gravity="0 0 -9.8" integrator="Euler"/>
  <visual>
    <global offwidth="1280" offheight="720" azimuth="135" elevation="-20"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <map znear="0.01" zfar="100"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.82 0.84 0.86" rgb2="0.62 0.65 0.68"/>
    <material name="floor" texture="grid" texrepeat="20 20" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="-0.3 -0.2 -1" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="10 10 0.1" material="floor" contype="1" conaffinity="1" condim="3"
          friction="1 0.005 0.0001"/>
    <body name="reference" mocap="true" pos="0 0 0.13">
      <geom name="reference_disc" type="cylinder" size="0.19 0.002" contype="0" conaffinity="0" group="2" rgba="0.2 0.9 0.3 0.3"/>
      <geom name="reference_x" type="capsule" fromto="0 0 0 0.15 0 0" size="0.004" contype="0" conaffinity="0" group="2"
            rgba="0.9 0.2 0.2 0.3"/>
    </body>
  </worldbody>
</mujoco>
