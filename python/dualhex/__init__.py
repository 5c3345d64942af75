"""dualhex: the dual-frame hexacopter, its MuJoCo engine plugin and controller, from Python.

    import dualhex
    result = dualhex.run("scenarios/yaw_turn.xml")
    print(result.summary["metrics"]["position_rms_m"])

run() and batch() fly scenarios with the C++ runner of dualhex-sim (the extension module
dualhex._core); Scenario loads, builds and changes them; plugin_path()/load_plugin() give the
engine plugin to the `mujoco` bindings; feedforward(model, data) is a vehicle's reference
feedforward as writable numpy views into data.plugin_state; models_dir() and scenarios_dir() are where the model
and scenario files are. With gymnasium installed, importing dualhex registers the environments
of dualhex.envs (dualhex/Hover-v0, dualhex/Track-v0).

Installed from a wheel, `import dualhex` also loads the bundled plugin into `mujoco`, so
mujoco.MjModel.from_xml_path(os.path.join(dualhex.models_dir(), "scene.xml")) just works. In a
checkout (the editable install of scripts/setup.sh) call dualhex.load_plugin() first: there the
plugin may come from any build tree (DUALHEX_PLUGIN_LIB, DUALHEX_BUILD_DIR), chosen by the caller.

dualhex.__version__ is the project's version (VERSION at the repository root);
dualhex.__mujoco_version__ the MuJoCo version this build links and requires (a wheel depends
on exactly mujoco-core==that). Both come from the build (_version.py, python/CMakeLists.txt).
"""

import importlib.util as _util

from . import _paths
from ._paths import (build_dir, load_plugin, models_dir, plugin_path, plugin_state_names, plugin_state_offset,
                     scenarios_dir)

# An editable install: the extension module lives in the build tree, not here (_paths.py).
_paths.add_build_tree(__path__)

from ._feedforward import Feedforward, controller_status, feedforward, vehicle_instances  # noqa: E402
from ._reference import AttitudeKey, Circle, FigureEight, Line, Push, Setpoint, Waypoints  # noqa: E402
from ._run import BatchResult, RunResult, batch, gain_fields, run, trace_columns  # noqa: E402
from ._scenario import Scenario  # noqa: E402

__all__ = [
    "AttitudeKey", "BatchResult", "Circle", "Feedforward", "FigureEight", "Line", "Push", "RunResult", "Scenario",
    "Setpoint", "Waypoints", "batch", "build_dir", "controller_status", "feedforward", "gain_fields", "load_plugin", "models_dir",
    "plugin_path", "plugin_state_names", "plugin_state_offset", "run", "scenarios_dir", "trace_columns",
    "vehicle_instances",
]


def __getattr__(name):
    # On first use, so that a checkout without a build still imports (plugin_path, the envs).
    if name in ("__version__", "__mujoco_version__"):
        try:
            from . import _version
        except ImportError:
            raise AttributeError(f"dualhex.{name}: no build found (its _version.py is generated into "
                                 f"{build_dir()}/python/dualhex/ by python/CMakeLists.txt); "
                                 "run scripts/setup.sh or set DUALHEX_BUILD_DIR") from None
        return getattr(_version, name)
    raise AttributeError(f"module 'dualhex' has no attribute {name!r}")


# A wheel: the plugin is its own (dualhex/lib/), so load it into mujoco now (the one cost is
# importing mujoco, which the package needs anyway; _core stays unloaded until a run).
if _paths.BUNDLED:
    load_plugin()


# The Gymnasium environments register themselves when imported; only where both exist.
if _util.find_spec("gymnasium") is not None and _util.find_spec("dualhex.envs") is not None:
    from . import envs  # noqa: F401,E402
