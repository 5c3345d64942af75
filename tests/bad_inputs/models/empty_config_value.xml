<!-- Broken on purpose (config tau_esc empty, which MuJoCo would take as absent): written by tests/bad_inputs/make_bad_models.py from
     models/dualhex.xml. dualhex-sim must refuse it with exit 2, naming the field. -->
<!--
  dualhex: the dual-frame hexacopter (vehicle only; include it in a scene, see scene.xml).
  Conventions and parameter reasons: models/README.md and /work/shared/DESIGN.md.
  Body frame B of "fuselage": x forward, y left, z up, origin at the composite centre of
  mass at zero tilt. Angles in degrees (compiler angle="degree"); joint margins would be
  radians. Every limit is declared limited="true" (autolimits would infer it; explicit is clearer).
  The rotors, their reactions and the controller are the engine plugin dualhex.vehicle
  (libdualhex_plugin, plugin/README.md): load the library before this model, or MuJoCo
  rejects the model with "unknown plugin".
-->
<mujoco model="dualhex">
  <!-- inertiafromgeom="false": only the explicit <inertial> elements carry mass, so the
       visual geoms and landing gear add nothing to m and J. -->
  <compiler angle="degree" inertiafromgeom="false" coordinate="local"/>
  <!-- The vehicle's own step, so that this file compiles alone at the rate its loops run at
       (frame_rate 1000 Hz needs timestep <= 1 ms; the plugin rejects a faster loop). A scene
       that includes it may set another; MjSpec.attach takes the parent's. -->
  <option timestep="0.001"/>

  <!-- The vehicle's engine plugin: every setting is a config key (plugin/README.md has the
       table with units, defaults and ranges; the values here are the defaults, written out).
       Its state (controller, sensors, estimator, RNG, per-run settings) is in
       mjData.plugin_state; the rotor speeds are the six actuators' activations. -->
  <extension>
    <plugin plugin="dualhex.vehicle">
      <instance name="dualhex">
        <!-- internal: the controller flies the vehicle to the reference; external: ctrl drives the ESCs. -->
        <config key="mode" value="internal"/>
        <!-- Propulsion (issue 13; models/README.md has the data set and its sources, every
             value here is derived from it in physics/propulsion_data.h): the APC 4.2x4
             prop (C_L; kappa is each rotor's gear[5]), the T-Motor F40-III 2400KV motor,
             a DShot ESC with active braking and a 6 ms speed loop, a 3S 1300 mAh LiPo. -->
        <config key="thrust_coefficient" value="5.221570012628015e-7"/>
        <config key="omega_max" value="2231.4446622439714"/>
        <config key="tau_esc" value=""/>
        <config key="rotor_inertia" value="3.24e-6"/>
        <config key="prop_inertia" value="1.9e-6"/>
        <config key="motor_kv" value="2400"/>
        <config key="motor_resistance" value="0.042"/>
        <config key="motor_no_load_current" value="1.0"/>
        <config key="motor_no_load_voltage" value="10"/>
        <config key="motor_pole_pairs" value="7"/>
        <config key="current_limit" value="45"/>
        <config key="active_braking" value="true"/>
        <config key="command_latency" value="0.001"/>
        <config key="telemetry_latency" value="0.001"/>
        <config key="telemetry_jitter" value="0.5"/>
        <config key="battery_cells" value="3"/>
        <config key="battery_capacity" value="1.3"/>
        <config key="battery_resistance" value="0.01002"/>
        <config key="battery_cell_ocv" value="2.654000 3.674569 3.725029 3.747692 3.772878 3.803362 3.841094 3.887992 3.945979 4.016975 4.102900"/>
        <config key="battery_soc" value="1"/>
        <config key="gyroscopic" value="true"/>
        <!-- The air (issue 14; plugin/README.md "Aerodynamics and wind"): each effect a switch,
             the floor plane's height for the ground effect, and the wind (mean m/s in world
             axes, Dryden turbulence none/light/moderate/severe, its seed). Gusts come from the
             scenarios' <gust> (or C++). -->
        <config key="aero.interference" value="true"/>
        <config key="aero.rotor_drag" value="true"/>
        <config key="aero.inflow" value="true"/>
        <config key="aero.ground_effect" value="true"/>
        <config key="aero.airframe_drag" value="true"/>
        <config key="aero.ground_height" value="0"/>
        <config key="wind.mean" value="0 0 0"/>
        <config key="wind.turbulence" value="none"/>
        <config key="wind.seed" value="1"/>
        <!-- Controller loop rates (Hz): position, attitude and allocation, frames and mixers. -->
        <config key="position_rate" value="200"/>
        <config key="attitude_rate" value="500"/>
        <config key="frame_rate" value="1000"/>
        <!-- ideal: the controller reads the truth; datasheet: the sensor models and the
             estimator (plugin/README.md), seeded by sensor_seed. -->
        <config key="sensing" value="ideal"/>
        <config key="sensor_seed" value="1"/>
      </instance>
    </plugin>
  </extension>

  <default>
    <default class="dualhex">
      <!-- Visual geoms: no collision, no mass (inertiafromgeom="false"). -->
      <geom contype="0" conaffinity="0" group="1" density="0"/>
      <site group="4" size="0.004" rgba="1 0.2 0.2 1"/>
      <joint limited="true" range="-20 20" damping="0" armature="0"
             solreflimit="0.002 1" solimplimit="0.99 0.999 0.001"/>
      <default class="dualhex_frame">
        <geom rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="dualhex_motor">
        <geom type="cylinder" size="0.014 0.008" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="dualhex_prop_top">
        <!-- 4.2-inch prop disc (APC 4.2x4): radius 0.05334 m, 2 mm thick, 20 mm above the arm. -->
        <geom type="cylinder" size="0.05334 0.001" group="2" rgba="0.1 0.45 1 0.35"/>
      </default>
      <default class="dualhex_prop_bottom">
        <geom type="cylinder" size="0.05334 0.001" group="2" rgba="1 0.45 0.1 0.35"/>
      </default>
      <default class="dualhex_foot">
        <!-- The only colliding geoms of the vehicle. priority="1": their contact
             parameters win over the floor's. Critically damped, 20 ms: no bounce. -->
        <geom type="sphere" size="0.01" contype="1" conaffinity="1" condim="3"
              priority="1" friction="1 0.005 0.0001" solref="0.02 1"
              solimp="0.9 0.95 0.001" rgba="0.1 0.1 0.1 1" group="1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- pos z = 0.31: nominal standing height (feet centres at -0.30, radius 0.01). -->
    <body name="fuselage" childclass="dualhex" pos="0 0 0.31">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="0.60" diaginertia="3.1e-3 2.6e-3 6.4e-4"/>

      <!-- Chase camera: follows the vehicle's centre of mass, orientation fixed in world. -->
      <camera name="chase" mode="trackcom" pos="-1.2 -1.2 0.6" xyaxes="1 -1 0 0.25 0.25 1"/>

      <site name="imu_fuselage" pos="0 0 0"/>

      <!-- Fuselage tube between the pivots, electronics box, pivot knuckles. -->
      <geom name="fuselage_tube" type="capsule" fromto="0 0 -0.2 0 0 0.2" size="0.012"
            rgba="0.3 0.3 0.32 1"/>
      <geom name="fuselage_box" type="box" size="0.03 0.025 0.04" rgba="0.2 0.25 0.3 1"/>
      <geom name="pivot_top" type="sphere" pos="0 0 0.2" size="0.016" rgba="0.6 0.6 0.6 1"/>
      <geom name="pivot_bottom" type="sphere" pos="0 0 -0.2" size="0.016" rgba="0.6 0.6 0.6 1"/>

      <!-- Landing gear: legs at azimuths 60, 180, 300 deg (between the bottom arms), feet
           at radius 0.2 m, centres at z = -0.30 (below the lowest bottom prop tip, about
           -0.26 at 20 deg tilt). -->
      <geom name="leg1" type="capsule" size="0.004" rgba="0.1 0.1 0.1 1"
            fromto="0.015 0.0259807621 -0.1 0.1 0.1732050808 -0.3"/>
      <geom name="leg2" type="capsule" size="0.004" rgba="0.1 0.1 0.1 1"
            fromto="-0.03 0 -0.1 -0.2 0 -0.3"/>
      <geom name="leg3" type="capsule" size="0.004" rgba="0.1 0.1 0.1 1"
            fromto="0.015 -0.0259807621 -0.1 0.1 -0.1732050808 -0.3"/>
      <geom name="foot1" class="dualhex_foot" pos="0.1 0.1732050807568877 -0.3"/>
      <geom name="foot2" class="dualhex_foot" pos="-0.2 0 -0.3"/>
      <geom name="foot3" class="dualhex_foot" pos="0.1 -0.1732050807568877 -0.3"/>

      <!-- Top frame: universal joint at p_t = (0, 0, 0.20); R = Rx(phi) Ry(theta). -->
      <body name="top_frame" pos="0 0 0.2">
        <joint name="top_roll" type="hinge" axis="1 0 0"/>
        <joint name="top_pitch" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.10" diaginertia="4.5e-4 4.5e-4 8.8e-4"/>
        <site name="imu_top" pos="0 0 0"/>
        <geom name="top_hub" class="dualhex_frame" type="cylinder" size="0.022 0.006"/>
        <geom name="top_arm1" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 0.06 0.1039230484541326 0"/>
        <geom name="top_arm2" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 -0.12 0 0"/>
        <geom name="top_arm3" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 0.06 -0.1039230484541326 0"/>
        <site name="rotor1" pos="0.06 0.1039230484541326 0"/>
        <site name="rotor2" pos="-0.12 0 0"/>
        <site name="rotor3" pos="0.06 -0.1039230484541326 0"/>
        <geom name="motor1" class="dualhex_motor" pos="0.06 0.1039230484541326 0.008"/>
        <geom name="motor2" class="dualhex_motor" pos="-0.12 0 0.008"/>
        <geom name="motor3" class="dualhex_motor" pos="0.06 -0.1039230484541326 0.008"/>
        <geom name="prop1" class="dualhex_prop_top" pos="0.06 0.1039230484541326 0.02"/>
        <geom name="prop2" class="dualhex_prop_top" pos="-0.12 0 0.02"/>
        <geom name="prop3" class="dualhex_prop_top" pos="0.06 -0.1039230484541326 0.02"/>
      </body>

      <!-- Bottom frame: universal joint at p_b = (0, 0, -0.20). -->
      <body name="bottom_frame" pos="0 0 -0.2">
        <joint name="bottom_roll" type="hinge" axis="1 0 0"/>
        <joint name="bottom_pitch" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="0.10" diaginertia="4.5e-4 4.5e-4 8.8e-4"/>
        <site name="imu_bottom" pos="0 0 0"/>
        <geom name="bottom_hub" class="dualhex_frame" type="cylinder" size="0.022 0.006"/>
        <geom name="bottom_arm4" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 0.12 0 0"/>
        <geom name="bottom_arm5" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 -0.06 0.1039230484541326 0"/>
        <geom name="bottom_arm6" class="dualhex_frame" type="capsule" size="0.005"
              fromto="0 0 0 -0.06 -0.1039230484541326 0"/>
        <site name="rotor4" pos="0.12 0 0"/>
        <site name="rotor5" pos="-0.06 0.1039230484541326 0"/>
        <site name="rotor6" pos="-0.06 -0.1039230484541326 0"/>
        <geom name="motor4" class="dualhex_motor" pos="0.12 0 0.008"/>
        <geom name="motor5" class="dualhex_motor" pos="-0.06 0.1039230484541326 0.008"/>
        <geom name="motor6" class="dualhex_motor" pos="-0.06 -0.1039230484541326 0.008"/>
        <geom name="prop4" class="dualhex_prop_bottom" pos="0.12 0 0.02"/>
        <geom name="prop5" class="dualhex_prop_bottom" pos="-0.06 0.1039230484541326 0.02"/>
        <geom name="prop6" class="dualhex_prop_bottom" pos="-0.06 -0.1039230484541326 0.02"/>
      </body>
    </body>

    <!-- Reference pose (moved by the plugin / runner through d->mocap_pos, mocap_quat), the
         vehicle's own: attached under a prefix (MjSpec.attach), it comes along as
         "PREFIX/reference". Ghost only: no collision, no mass, group 2, alpha 0.3. -->
    <body name="reference" mocap="true" pos="0 0 0.31">
      <geom name="reference_tube" type="capsule" fromto="0 0 -0.2 0 0 0.2" size="0.012"
            contype="0" conaffinity="0" group="2" rgba="0.2 0.9 0.3 0.3"/>
      <geom name="reference_top" type="cylinder" pos="0 0 0.2" size="0.17 0.002"
            contype="0" conaffinity="0" group="2" rgba="0.2 0.9 0.3 0.3"/>
      <geom name="reference_bottom" type="cylinder" pos="0 0 -0.2" size="0.17 0.002"
            contype="0" conaffinity="0" group="2" rgba="0.2 0.9 0.3 0.3"/>
      <geom name="reference_x" type="capsule" fromto="0 0 0 0.15 0 0" size="0.004"
            contype="0" conaffinity="0" group="2" rgba="0.9 0.2 0.2 0.3"/>
    </body>
  </worldbody>

  <!-- Rotors: actuators of the plugin instance. ctrl u in [0,1] = ESC command (external
       mode); act = rotor speed w in rad/s (the plugin keeps it in [0, omega_max]).
       actuator_force = thrust C_L w^2 along the site's z; gear = (0 0 1 0 0 -/+kappa) turns
       it into the drag torque -kappa f (top, CCW) / +kappa f (bottom, CW) about that axis. -->
  <actuator>
    <plugin name="rotor1" instance="dualhex" site="rotor1" gear="0 0 1 0 0 -0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
    <plugin name="rotor2" instance="dualhex" site="rotor2" gear="0 0 1 0 0 -0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
    <plugin name="rotor3" instance="dualhex" site="rotor3" gear="0 0 1 0 0 -0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
    <plugin name="rotor4" instance="dualhex" site="rotor4" gear="0 0 1 0 0 0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
    <plugin name="rotor5" instance="dualhex" site="rotor5" gear="0 0 1 0 0 0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
    <plugin name="rotor6" instance="dualhex" site="rotor6" gear="0 0 1 0 0 0.014275714276855098" actdim="1" ctrllimited="true" ctrlrange="0 1"/>
  </actuator>

  <!-- MuJoCo's own ideal IMU signals (for logging and checks), then the plugin's sensors: what
       the vehicle's BMI088, two MPU6050 and UWB tag read (datasheet models with sensing =
       "datasheet", the truth with "ideal") and the estimate the controller flies on
       (plugin/README.md, "Sensors"). -->
  <sensor>
    <gyro name="fuselage_gyro" site="imu_fuselage"/>
    <accelerometer name="fuselage_accel" site="imu_fuselage"/>
    <gyro name="top_gyro" site="imu_top"/>
    <accelerometer name="top_accel" site="imu_top"/>
    <gyro name="bottom_gyro" site="imu_bottom"/>
    <accelerometer name="bottom_accel" site="imu_bottom"/>
    <framepos name="fuselage_pos" objtype="site" objname="imu_fuselage"/>
    <framequat name="fuselage_quat" objtype="site" objname="imu_fuselage"/>
    <plugin name="bmi088_gyro" instance="dualhex"/>
    <plugin name="bmi088_accel" instance="dualhex"/>
    <plugin name="top_mpu6050_gyro" instance="dualhex"/>
    <plugin name="top_mpu6050_accel" instance="dualhex"/>
    <plugin name="bottom_mpu6050_gyro" instance="dualhex"/>
    <plugin name="bottom_mpu6050_accel" instance="dualhex"/>
    <plugin name="uwb_position" instance="dualhex"/>
    <plugin name="uwb_velocity" instance="dualhex"/>
    <plugin name="estimate_position" instance="dualhex"/>
    <plugin name="estimate_velocity" instance="dualhex"/>
    <plugin name="estimate_attitude" instance="dualhex"/>
    <plugin name="estimate_tilts" instance="dualhex"/>
    <plugin name="controller_status" instance="dualhex"/>
  </sensor>
</mujoco>
