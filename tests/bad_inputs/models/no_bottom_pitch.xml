<!--
  dualhex: the dual-frame hexacopter (vehicle only; include it in a scene, see scene.xml).
  Conventions and parameter reasons: models/README.md and /work/shared/DESIGN.md.
  Body frame B of "fuselage": x forward, y left, z up, origin at the composite centre of
  mass at zero tilt. Angles in degrees (compiler angle="degree"); joint margins would be
  radians. MuJoCo 2.2.2 has no autolimits: every limit is declared limited="true".
  The rotor plugin (plugin/) implements the user actuator dynamics and gain; without it
  MuJoCo's user dyn/gain return 0 and the rotors are inert.
-->
<mujoco model="dualhex">
  <!-- inertiafromgeom="false": only the explicit <inertial> elements carry mass, so the
       visual geoms and landing gear add nothing to m and J. -->
  <compiler angle="degree" inertiafromgeom="false" coordinate="local"/>

  <!-- The plugin keeps controller / filter / sensor / RNG state here and checks the size. -->
  <size nuserdata="512"/>

  <custom>
    <!-- Rotor (motor bell + 4-inch prop) inertia about the spin axis, kg m^2. -->
    <numeric name="dualhex_rotor_inertia" data="4e-6"/>
    <!-- 1: the plugin applies the rotors' gyroscopic and spin-up reaction torques. -->
    <numeric name="dualhex_gyroscopic" data="1"/>
  </custom>

  <default>
    <default class="dualhex">
      <!-- Visual geoms: no collision, no mass (inertiafromgeom="false"). -->
      <geom contype="0" conaffinity="0" group="1" density="0"/>
      <site group="4" size="0.004" rgba="1 0.2 0.2 1"/>
      <joint limited="true" range="-20 20" damping="0" armature="0"
             solreflimit="0.002 1" solimplimit="0.99 0.999 0.001"/>
      <general dyntype="user" gaintype="user" biastype="none"
               ctrllimited="true" ctrlrange="0 1" actlimited="true" actrange="0 2600"
               dynprm="0.020 0.030 0.006" gainprm="3.846153846153846e-7"/>
      <default class="dualhex_frame">
        <geom rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="dualhex_motor">
        <geom type="cylinder" size="0.014 0.008" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="dualhex_prop_top">
        <!-- 4-inch prop disc: radius 0.0508 m, 2 mm thick, 20 mm above the arm. -->
        <geom type="cylinder" size="0.0508 0.001" group="2" rgba="0.1 0.45 1 0.35"/>
      </default>
      <default class="dualhex_prop_bottom">
        <geom type="cylinder" size="0.0508 0.001" group="2" rgba="1 0.45 0.1 0.35"/>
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
        <!-- bottom_pitch removed -->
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
  </worldbody>

  <!-- Rotors: ctrl u in [0,1] = ESC command; act = rotor speed w in rad/s, [0, 2600].
       dynprm = (spin-up tau 0.020 s, spin-down tau 0.030 s, closed-loop ESC tau 0.006 s;
       0 = open loop). gainprm[0] = C_L (f = C_L w^2). gear = (0 0 1 0 0 -/+kappa):
       thrust along the site z, reaction torque -kappa f (top, CCW) / +kappa f (bottom, CW). -->
  <actuator>
    <general name="rotor1" class="dualhex" site="rotor1" gear="0 0 1 0 0 -0.016"/>
    <general name="rotor2" class="dualhex" site="rotor2" gear="0 0 1 0 0 -0.016"/>
    <general name="rotor3" class="dualhex" site="rotor3" gear="0 0 1 0 0 -0.016"/>
    <general name="rotor4" class="dualhex" site="rotor4" gear="0 0 1 0 0 0.016"/>
    <general name="rotor5" class="dualhex" site="rotor5" gear="0 0 1 0 0 0.016"/>
    <general name="rotor6" class="dualhex" site="rotor6" gear="0 0 1 0 0 0.016"/>
  </actuator>

  <!-- Ideal (noise-free) IMU signals; the plugin adds datasheet noise if asked. -->
  <sensor>
    <gyro name="fuselage_gyro" site="imu_fuselage"/>
    <accelerometer name="fuselage_accel" site="imu_fuselage"/>
    <gyro name="top_gyro" site="imu_top"/>
    <accelerometer name="top_accel" site="imu_top"/>
    <gyro name="bottom_gyro" site="imu_bottom"/>
    <accelerometer name="bottom_accel" site="imu_bottom"/>
    <framepos name="fuselage_pos" objtype="site" objname="imu_fuselage"/>
    <framequat name="fuselage_quat" objtype="site" objname="imu_fuselage"/>
  </sensor>
</mujoco>
