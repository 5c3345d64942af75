"""The vehicle model as the environments (and the viewer) build it, and what they read off it.

Everything here uses the official `mujoco` bindings with the dualhex engine plugin loaded
(dualhex.load_plugin()); nothing of the C++ runner.
"""

import os

import mujoco
import numpy as np

from .._paths import load_plugin, models_dir, plugin_state_offset, plugin_state_size

FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS
MOCAP = mujoco.mjtState.mjSTATE_MOCAP_POS | mujoco.mjtState.mjSTATE_MOCAP_QUAT
CTRL = mujoco.mjtState.mjSTATE_CTRL

class Layout:
    """Offsets (relative to the instance's plugin_stateadr) of what this package writes, asked
    of the plugin library by name (dualhex.plugin_state_offset; plugin_state_offsets.h), so a
    field added to a struct of the plugin moves them without breaking this package."""

    def __init__(self):
        self.feedforward = plugin_state_offset("feedforward")
        self.rotor_run = plugin_state_offset("rotor_run")
        self.rotor_run_size = plugin_state_size("rotor_run")
        # Within the rotor run settings (rotor_run(d) below starts there).
        self.fault_time = plugin_state_offset("rotor_run.fault_time_s") - self.rotor_run
        self.fault_scale = plugin_state_offset("rotor_run.fault_thrust_scale") - self.rotor_run
        self.fault_kind = plugin_state_offset("rotor_run.fault_kind") - self.rotor_run
        # The propulsion state: ESC integrators (the delay lines' rows follow the fixed parts,
        # as many as the latencies need at the timestep: dualhex_delay_lines).
        self.propulsion = plugin_state_offset("propulsion")
        self.esc_integral = plugin_state_offset("propulsion.esc_integral_A")
        self.delay_lines = plugin_state_offset("delay_lines")


PLUGIN_SENSORS = ("bmi088_gyro", "bmi088_accel", "top_mpu6050_gyro", "top_mpu6050_accel",
                  "bottom_mpu6050_gyro", "bottom_mpu6050_accel", "uwb_position", "uwb_velocity",
                  "estimate_position", "estimate_velocity", "estimate_attitude", "estimate_tilts")


def scene_path():
    return os.path.join(models_dir(), "scene.xml")


def build_model(config=None, timestep=None, scene=None):
    """Compiles `scene` (default models/scene.xml) with the dualhex.vehicle instance's config
    keys overridden by `config` (a dict key -> value; values are written as MuJoCo reads them:
    str(value), booleans as true/false). An unknown key or a value out of range raises
    ValueError with MuJoCo's / the plugin's message naming the key and the allowed range."""
    load_plugin()
    spec = mujoco.MjSpec.from_file(scene or scene_path())
    instances = [p for p in spec.plugins if p.plugin_name == "dualhex.vehicle"]
    if len(instances) != 1:
        raise ValueError(f"{scene or scene_path()}: expected one dualhex.vehicle plugin instance, "
                         f"found {len(instances)}")
    merged = dict(instances[0].config)
    for key, value in (config or {}).items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, (list, tuple, np.ndarray)):
            value = " ".join(repr(float(v)) for v in value)
        elif isinstance(value, float):
            value = repr(value)
        merged[str(key)] = str(value)
    instances[0].config = merged
    if timestep is not None:
        spec.option.timestep = float(timestep)
    return spec.compile(), merged


class Vehicle:
    """Indices and constants of the vehicle in a compiled model."""

    def __init__(self, m, config):
        self.m = m
        self.fuselage = m.body("fuselage").id
        self.bodies = [b for b in range(m.nbody) if m.body_rootid[b] == self.fuselage]
        self.mass = float(m.body_mass[self.bodies].sum())
        self.gravity = float(-m.opt.gravity[2])
        jnt = m.body_jntadr[self.fuselage]
        self.root_qpos = int(m.jnt_qposadr[jnt])
        self.root_dof = int(m.jnt_dofadr[jnt])
        hinges = ("top_roll", "top_pitch", "bottom_roll", "bottom_pitch")
        self.hinge_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in hinges])
        self.hinge_dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in hinges])
        self.rotor_act = np.array([m.actuator_actadr[m.actuator(f"rotor{i}").id] for i in range(1, 7)])
        self.rotor_ctrl = np.array([m.actuator(f"rotor{i}").id for i in range(1, 7)])
        self.C_L = float(config["thrust_coefficient"])
        self.omega_max = float(config["omega_max"])
        self.mocap = int(m.body_mocapid[m.body("reference").id])
        self.plugin_adr = int(m.plugin_stateadr[0])
        self.layout = Layout()
        self.nstate = mujoco.mj_stateSize(m, FULL)
        # FULLPHYSICS ends with the plugin state (mj_getState's order: time, qpos, qvel, act,
        # history, plugin state).
        self.state_plugin = self.nstate - int(m.npluginstate) + self.plugin_adr
        self.state_time = 0
        self.sensor_slices = []
        for name in PLUGIN_SENSORS:
            s = m.sensor(name)
            self.sensor_slices.append(slice(int(s.adr[0]), int(s.adr[0] + s.dim[0])))
        self.nsensor_obs = sum(sl.stop - sl.start for sl in self.sensor_slices)

    def hover_speed(self):
        """Rotor speed (rad/s) at which the six thrusts carry the vehicle's weight in free air."""
        return float(np.sqrt(self.mass * self.gravity / 6.0 / self.C_L))

    def hover_command(self):
        """The ESC command of hover speed, on the DShot grid the plugin quantises every command
        to (k / 1999, plugin/README.md): up to 0.5/1999 of w_max from the exact hover speed."""
        return float(np.round(self.hover_speed() / self.omega_max * 1999.0) / 1999.0)

    def feedforward(self, d):
        """The writable feedforward slots of d.plugin_state (12 doubles)."""
        a = self.plugin_adr + self.layout.feedforward
        return d.plugin_state[a:a + 12]

    def rotor_run(self, d):
        """The writable RotorRunState of d.plugin_state (from its first field)."""
        a = self.plugin_adr + self.layout.rotor_run
        return d.plugin_state[a:a + self.layout.rotor_run_size]


def quat_from_euler_zyx(roll, pitch, yaw):
    """Unit quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.array([cy * cp * cr + sy * sp * sr,
                     cy * cp * sr - sy * sp * cr,
                     cy * sp * cr + sy * cp * sr,
                     sy * cp * cr - cy * sp * sr])


def place_vehicle(veh, d, com_W, quat, vel_W=(0.0, 0.0, 0.0), on_ground=False):
    """Puts the vehicle's composite centre of mass at com_W with fuselage attitude quat and
    velocity vel_W, hinges as they are (the runner's place_vehicle, apps/runner/flight_core.cc):
    on_ground lowers it until its lowest colliding geom touches z = 0."""
    m = veh.m
    q = d.qpos[veh.root_qpos:veh.root_qpos + 7]
    q[3:7] = quat
    q[0:3] = 0.0
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    q[0:3] = np.asarray(com_W, dtype=float) - d.subtree_com[veh.fuselage]
    if on_ground:
        mujoco.mj_kinematics(m, d)
        lowest = np.inf
        for g in range(m.ngeom):
            if m.body_rootid[m.geom_bodyid[g]] != veh.fuselage or m.geom_contype[g] == 0:
                continue
            lowest = min(lowest, d.geom_xpos[g, 2] - m.geom_rbound[g])
        if np.isfinite(lowest):
            q[2] -= lowest
    d.qvel[veh.root_dof:veh.root_dof + 3] = vel_W
    mujoco.mj_kinematics(m, d)


def pinned_preroll(veh, d, seconds, before_step=None):
    """Spins the rotors up and lets the ESC loops settle while the vehicle's pose is held:
    after each mj_step qpos and qvel are put back. What is left is a hover state whose rotor
    speeds, ESC integrators and delay lines are the plugin's own steady state (nothing of
    plugin_state is written by hand). `before_step(d)` sets ctrl or the reference."""
    m = veh.m
    qpos = d.qpos.copy()
    qvel = d.qvel.copy()
    for _ in range(int(round(seconds / m.opt.timestep))):
        if before_step is not None:
            before_step(d)
        mujoco.mj_step(m, d)
        d.qpos[:] = qpos
        d.qvel[:] = qvel
    d.qacc_warmstart[:] = 0.0


def kinematics(m, d):
    """Position and velocity dependent quantities the observations read (no plugin call:
    the controller and sensors run only inside mj_step)."""
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    mujoco.mj_comVel(m, d)
    mujoco.mj_subtreeVel(m, d)


def vehicle_state(veh, d):
    """Composite centre of mass, its velocity (W), the fuselage rotation matrix R_WB (row
    major), body rates (B), hinge angles and rates, rotor speeds / w_max. Call kinematics first."""
    R = d.xmat[veh.fuselage].copy()
    return dict(
        p=d.subtree_com[veh.fuselage].copy(),
        v=d.subtree_linvel[veh.fuselage].copy(),
        R=R,
        w=d.qvel[veh.root_dof + 3:veh.root_dof + 6].copy(),  # free joint: angular velocity in body axes
        hinge=d.qpos[veh.hinge_qpos].copy(),
        hinge_rate=d.qvel[veh.hinge_dof].copy(),
        rotor=d.act[veh.rotor_act] / veh.omega_max,
    )


def tilt_angle(R):
    """Angle between the fuselage axis and the world vertical, rad (R row major, 9 numbers)."""
    return float(np.arccos(np.clip(R[8], -1.0, 1.0)))


def yaw_of(R):
    """Z-Y-X yaw of R (row major)."""
    return float(np.arctan2(R[3], R[0]))
