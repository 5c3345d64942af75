"""dualhex.feedforward(model, data, vehicle=None): the reference feedforward of a dualhex.vehicle
instance, as writable numpy views into data.plugin_state (plugin/README.md "Modes and the
reference").

The views sit where the plugin reads its ReferenceFeedforward (plugin/include/dualhex/plugin/
vehicle_plugin.h): model.plugin_stateadr[instance] plus the offset the plugin library reports
(dualhex_plugin_state_offset("feedforward"), plugin_state_offsets.h), never a number written here.
"""

import numpy as np

from . import _paths

_PARTS = ("v_W", "a_W", "w_B", "dw_B")
_C_NAMES = {"v_W": "feedforward.v_W", "a_W": "feedforward.a_W", "w_B": "feedforward.w_B",
            "dw_B": "feedforward.dw_B_rad_s2"}


def vehicle_instances(model):
    """{instance name: plugin instance id} of every dualhex.vehicle instance in `model`, in id order
    (a model made with MjSpec.attach(..., prefix="a/") names its instance "a/dualhex")."""
    import mujoco

    slot = _paths._offsets().dualhex_vehicle_plugin_slot()
    if slot < 0:
        raise RuntimeError("dualhex: the engine plugin dualhex.vehicle is not registered "
                           "(dualhex.load_plugin() loads it)")
    return {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_PLUGIN, i) or f"#{i}": i
            for i in range(model.nplugin) if model.plugin[i] == slot}


def _instance(model, vehicle, who):
    """(name, plugin instance id) of the dualhex.vehicle instance `vehicle` (None: the only one)."""
    instances = vehicle_instances(model)
    if not instances:
        raise ValueError(f"{who}: the model has no dualhex.vehicle plugin instance")
    if vehicle is None:
        if len(instances) > 1:
            raise ValueError(f"{who}: the model has {len(instances)} dualhex.vehicle instances; "
                             f"name one: vehicle= one of {', '.join(map(repr, instances))}")
        vehicle = next(iter(instances))
    if vehicle not in instances:
        raise ValueError(f"{who}: no dualhex.vehicle instance {vehicle!r}; "
                         f"the model has {', '.join(map(repr, instances))}")
    return vehicle, instances[vehicle]


STATUS_FIELDS = ("saturated", "attitude_reference_clamped", "lateral_share", "torque_share", "lost_control")


def controller_status(model, data, vehicle=None):
    """The controller's status of the dualhex.vehicle instance `vehicle` at the last mj_forward or
    mj_step, as the controller_status plugin sensor gives it: {"saturated": 0/1 (a rotor command at
    its limit), "attitude_reference_clamped": 0/1 (the roll/pitch reference cut to the attitude
    limit), "lateral_share", "torque_share" (what the allocation could give, 1: all),
    "lost_control": 0/1 (more than 1 m or 45 deg from the reference)}. Works with or without
    that sensor in the model."""
    import ctypes

    _, instance = _instance(model, vehicle, "dualhex.controller_status")
    lib = _paths._offsets()
    out = (ctypes.c_double * len(STATUS_FIELDS))()
    fn = lib.dualhex_controller_status
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.POINTER(ctypes.c_double)]
    if fn(model._address, data._address, instance, out) != 0:
        raise ValueError("dualhex.controller_status: instance is not a dualhex.vehicle of this process's plugin")
    return dict(zip(STATUS_FIELDS, list(out)))


class Feedforward:
    """The reference feedforward of one dualhex.vehicle instance of one mjData.

    Four writable float64 views of shape (3,) into data.plugin_state, read by the controller at
    each of its ticks (zero after mj_resetData; the plugin never writes them):
      v_W   m/s      reference velocity of the composite centre of mass, world axes
      a_W   m/s^2    its acceleration, world axes
      w_B   rad/s    body rate of the reference attitude, in the reference's own axes
      dw_B  rad/s^2  its angular acceleration, same axes
    `array` is all four as one (4, 3) view (rows in that order). Assigning an attribute writes
    into the state (`ff.v_W = (0.5, 0, 0)` is `ff.v_W[:] = (0.5, 0, 0)`); `ff.clear()` zeroes all.
    The views stay valid as long as `data` lives (mj_resetData, mj_setState keep its memory).
    """

    __slots__ = ("instance", "name", "array", "_views")

    def __init__(self, name, instance, array):
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "instance", instance)
        object.__setattr__(self, "array", array)
        object.__setattr__(self, "_views", {p: array[k] for k, p in enumerate(_PARTS)})

    def __getattr__(self, part):
        views = object.__getattribute__(self, "_views")
        if part in views:
            return views[part]
        raise AttributeError(f"dualhex.Feedforward has no {part!r}; it has {', '.join(_PARTS)}, array")

    def __setattr__(self, part, value):
        if part not in _PARTS:
            raise AttributeError(f"dualhex.Feedforward: cannot set {part!r}; settable: {', '.join(_PARTS)}")
        self._views[part][:] = value

    def clear(self):
        self.array[:] = 0.0

    def __repr__(self):
        rows = ", ".join(f"{p}={self._views[p].tolist()}" for p in _PARTS)
        return f"<dualhex.Feedforward of {self.name!r}: {rows}>"


def feedforward(model, data, vehicle=None):
    """The reference feedforward of the dualhex.vehicle instance `vehicle` of (model, data): a
    Feedforward with writable views .v_W, .a_W, .w_B, .dw_B (each (3,)) and .array ((4, 3)) into
    data.plugin_state. `vehicle`: the instance's name ("dualhex" in models/dualhex.xml, "a/dualhex"
    after MjSpec.attach with prefix "a/"); None when the model has exactly one. An unknown name,
    or None with several instances, raises ValueError naming the instances there are."""
    vehicle, instance = _instance(model, vehicle, "dualhex.feedforward")
    state = data.plugin_state
    if state.shape != (model.npluginstate,):
        raise ValueError(f"dualhex.feedforward: data has {state.shape[0]} plugin_state doubles, the model "
                         f"{model.npluginstate}: is data made from this model?")
    start = int(model.plugin_stateadr[instance]) + _paths.plugin_state_offset("feedforward")
    size = _paths.plugin_state_size("feedforward")
    # The layout this view assumes (four 3-vectors, in order), checked against the library's.
    for k, part in enumerate(_PARTS):
        name = _C_NAMES[part]
        if (_paths.plugin_state_offset(name) - _paths.plugin_state_offset("feedforward") != 3 * k
                or _paths.plugin_state_size(name) != 3):
            raise RuntimeError(f"dualhex.feedforward: the plugin's {name} is not doubles {3 * k}..{3 * k + 2} "
                               "of its feedforward: this package does not match its plugin library")
    if size != 12 or start + size > model.plugin_stateadr[instance] + model.plugin_statenum[instance]:
        raise RuntimeError("dualhex.feedforward: the plugin's feedforward block does not fit its state")
    array = state[start:start + size].reshape(4, 3)
    if not np.shares_memory(array, data.plugin_state):
        raise RuntimeError("dualhex.feedforward: could not make a view into data.plugin_state")
    return Feedforward(vehicle, instance, array)
