#!/usr/bin/env python3
"""Writes the comparison vehicles of issue 8 (models/README.md, docs/efficiency.md):

  models/fixed_tilt_hex_20.xml, models/fixed_tilt_hex_30.xml  fixed-tilt hexarotor (OTHex-style)
  models/coplanar_hex.xml                                     conventional hexacopter (alpha = 0)
  models/fixed_tilt_scene_20.xml, fixed_tilt_scene_30.xml, coplanar_scene.xml   each on the floor

One rigid body "airframe" of the dual-frame vehicle's mass and inertia (0.8 kg,
diag(0.0120, 0.0115, 0.0024) kg m^2), six of its rotors (same actuator class) on a hexagon
of radius L = 0.14 m at azimuths 0, 60, ..., 300 deg, spins alternating (rotor1 CCW), each
rotor canted about its own arm by beta_i = spin_i * alpha: the tangential thrust component's
yaw moment then adds to the rotor's drag torque (yaw authority L sin(alpha) + kappa cos(alpha)
per newton instead of kappa). The site orientation is the cant: quat = qz(azimuth) qx(beta).

Run: .venv/bin/python scripts/make_rigid_hex_models.py  (from the repository root)
"""
import math
import os

L = 0.14          # m, arm radius: motors of ~20 g at 0.14 m give Izz ~ 6*0.02*0.14^2 = 0.00235 (the paper's 0.0024)
KAPPA = 0.014275714276855098  # m, as dualhex.xml (physics/propulsion_data.h)
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models")


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def rotate(q, v):
    w, x, y, z = q
    p = qmul(qmul(q, (0.0, v[0], v[1], v[2])), (w, -x, -y, -z))
    return p[1:]


def f(v):
    return "%.15g" % (0.0 if abs(v) < 1e-15 else v)


def vec(v):
    return " ".join(f(c) for c in v)


def vehicle(name, alpha_deg):
    a = math.radians(alpha_deg)
    sites, geoms, acts = [], [], []
    for i in range(6):
        psi = math.radians(60.0 * i)
        spin = 1.0 if i % 2 == 0 else -1.0
        beta = spin * a
        q = qmul((math.cos(psi / 2), 0.0, 0.0, math.sin(psi / 2)), (math.cos(beta / 2), math.sin(beta / 2), 0.0, 0.0))
        p = (L * math.cos(psi), L * math.sin(psi), 0.0)
        z = rotate(q, (0.0, 0.0, 1.0))
        motor = tuple(p[k] + 0.008 * z[k] for k in range(3))
        prop = tuple(p[k] + 0.02 * z[k] for k in range(3))
        n = i + 1
        sites.append(f'      <site name="rotor{n}" pos="{vec(p)}" quat="{vec(q)}"/>')
        geoms.append(f'      <geom name="arm{n}" class="rigidhex_frame" type="capsule" size="0.005" fromto="0 0 0 {vec(p)}"/>')
        geoms.append(f'      <geom name="motor{n}" class="rigidhex_motor" pos="{vec(motor)}" quat="{vec(q)}"/>')
        cls = "rigidhex_prop_ccw" if spin > 0 else "rigidhex_prop_cw"
        geoms.append(f'      <geom name="prop{n}" class="{cls}" pos="{vec(prop)}" quat="{vec(q)}"/>')
        acts.append(f'    <plugin name="rotor{n}" instance="rigidhex" site="rotor{n}" gear="0 0 1 0 0 {f(-spin * KAPPA)}" actdim="1" ctrllimited="true" ctrlrange="0 1"/>')
    feet = []
    for k, az in enumerate((30.0, 150.0, 270.0)):
        r = math.radians(az)
        foot = (0.12 * math.cos(r), 0.12 * math.sin(r), -0.12)
        feet.append(f'      <geom name="leg{k + 1}" type="capsule" size="0.004" rgba="0.1 0.1 0.1 1" fromto="0 0 -0.02 {vec(foot)}"/>')
        feet.append(f'      <geom name="foot{k + 1}" class="rigidhex_foot" pos="{vec(foot)}"/>')
    kind = "coplanar hexacopter (alpha = 0: rotor axes parallel, underactuated)" if alpha_deg == 0 else \
        f"fixed-tilt hexarotor, rotors canted alternately by +-{alpha_deg:g} deg about their arms (OTHex-style)"
    return f'''<!--
  {name}: {kind}.
  Written by scripts/make_rigid_hex_models.py (edit that, not this). Issue 8's comparison
  vehicle: the dual-frame vehicle's mass, inertia and rotors on one rigid body; flown by
  the engine plugin dualhex.rigid (plugin/rigid_multirotor.h: dual-frame body controller +
  general allocation; load libdualhex_plugin first).
  Arm radius L = {L} m; rotor i at azimuth 60 (i-1) deg, spin +1 (CCW) for odd i, cant
  beta_i = spin_i * alpha about the arm (site quat = qz(azimuth) qx(beta)).
-->
<mujoco model="{name}">
  <compiler angle="degree" inertiafromgeom="false" coordinate="local"/>
  <custom>
    <!-- Documentation only (the plugin reads the geometry from the sites). -->
    <numeric name="rigidhex_cant_deg" data="{alpha_deg:g}"/>
  </custom>
  <!-- The rotors' constants as dualhex.xml's (plugin/README.md, the table of config keys). -->
  <extension>
    <plugin plugin="dualhex.rigid">
      <instance name="rigidhex">
        <config key="thrust_coefficient" value="5.221570012628015e-7"/>
        <config key="omega_max" value="2231.4446622439714"/>
        <config key="tau_esc" value="0.006"/>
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
      </instance>
    </plugin>
  </extension>
  <default>
    <default class="rigidhex">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
      <site group="4" size="0.004" rgba="1 0.2 0.2 1"/>
      <default class="rigidhex_frame"><geom rgba="0.15 0.15 0.15 1"/></default>
      <default class="rigidhex_motor"><geom type="cylinder" size="0.014 0.008" rgba="0.75 0.75 0.78 1"/></default>
      <default class="rigidhex_prop_ccw"><geom type="cylinder" size="0.05334 0.001" group="2" rgba="0.1 0.45 1 0.35"/></default>
      <default class="rigidhex_prop_cw"><geom type="cylinder" size="0.05334 0.001" group="2" rgba="1 0.45 0.1 0.35"/></default>
      <default class="rigidhex_foot">
        <geom type="sphere" size="0.01" contype="1" conaffinity="1" condim="3" priority="1"
              friction="1 0.005 0.0001" solref="0.02 1" solimp="0.9 0.95 0.001" rgba="0.1 0.1 0.1 1" group="1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="airframe" childclass="rigidhex" pos="0 0 0.13">
      <freejoint name="root"/>
      <!-- The dual-frame vehicle's composite mass and inertia (the paper's m and J). -->
      <inertial pos="0 0 0" mass="0.8" diaginertia="0.0120 0.0115 0.0024"/>
      <camera name="chase" mode="trackcom" pos="-1.2 -1.2 0.6" xyaxes="1 -1 0 0.25 0.25 1"/>
      <site name="imu_airframe" pos="0 0 0"/>
      <geom name="hub" class="rigidhex_frame" type="cylinder" size="0.04 0.015" rgba="0.2 0.25 0.3 1"/>
{chr(10).join(geoms)}
{chr(10).join(feet)}
{chr(10).join(sites)}
    </body>
  </worldbody>
  <!-- Same rotors as dualhex.xml: ctrl = ESC command, act = rotor speed (rad/s), force along
       the site z = C_L w^2, gear[5] = -spin kappa: the drag reaction about the rotor axis. -->
  <actuator>
{chr(10).join(acts)}
  </actuator>
</mujoco>
'''


def scene(name, vehicle_file):
    return f'''<!-- {name}: {vehicle_file} on the floor of scene.xml (written by scripts/make_rigid_hex_models.py). -->
<mujoco model="{name}">
  <include file="{vehicle_file}"/>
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
'''


for alpha, veh, scn in ((20.0, "fixed_tilt_hex_20", "fixed_tilt_scene_20"), (30.0, "fixed_tilt_hex_30", "fixed_tilt_scene_30"),
                        (0.0, "coplanar_hex", "coplanar_scene")):
    with open(os.path.join(ROOT, veh + ".xml"), "w") as fh:
        fh.write(vehicle(veh, alpha))
    with open(os.path.join(ROOT, scn + ".xml"), "w") as fh:
        fh.write(scene(scn, veh + ".xml"))
    print("wrote", veh, scn)
