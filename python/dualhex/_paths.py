"""Where dualhex's files are: the build tree, the plugin library, the models and scenarios.

Each is looked up in this order, first hit wins:
  1. the environment variable (DUALHEX_PLUGIN_LIB, DUALHEX_MODELS_DIR, DUALHEX_SCENARIOS_DIR);
  2. the files bundled in this package (a wheel: dualhex/lib/, dualhex/share/models/,
     dualhex/share/scenarios/);
  3. only outside a wheel, the build and source trees (an editable install: the source package
     python/dualhex/ and the build tree named by DUALHEX_BUILD_DIR, else the checkout's build/
     that scripts/setup.sh makes).
A wheel is the package that bundles dualhex/lib/libdualhex_plugin.so (BUNDLED): it holds all
its files (_core, _version.py among them) and never looks at a build tree.

The build tree's BUILD/python/dualhex/ holds the extension module _core, _build_config.py, _version.py
(python/CMakeLists.txt writes them there, never into the source tree); add_build_tree() puts
that folder on the package's __path__ so that `from . import _core` finds it.
"""

import importlib
import os

_PKG = os.path.dirname(os.path.abspath(__file__))
_CHECKOUT = os.path.dirname(os.path.dirname(_PKG))  # python/dualhex -> repository root
_LIB_NAME = "libdualhex_plugin.so"
BUNDLED = os.path.isfile(os.path.join(_PKG, "lib", _LIB_NAME))


def _first_existing(kind, candidates):
    for path in candidates:
        if path and os.path.exists(path):
            return os.path.abspath(path)
    listed = "\n  ".join(p for p in candidates if p)
    raise FileNotFoundError(f"dualhex: no {kind} found; looked at:\n  {listed}\n"
                            "Build the project (scripts/setup.sh) or set the environment variable.")


def build_dir():
    """The build tree this package uses in a checkout: $DUALHEX_BUILD_DIR, else the checkout's build/."""
    return os.path.abspath(os.environ.get("DUALHEX_BUILD_DIR") or os.path.join(_CHECKOUT, "build"))


def add_build_tree(package_path):
    """Appends BUILD/python/dualhex to the package's __path__ (where _core and _build_config are)."""
    if BUNDLED:
        return
    folder = os.path.join(build_dir(), "python", "dualhex")
    if os.path.isdir(folder) and folder not in package_path:
        package_path.append(folder)


def _build_config():
    """The build tree's _build_config module, or None (a wheel, or no build yet)."""
    if BUNDLED:
        return None
    try:
        return importlib.import_module("dualhex._build_config")
    except ImportError:
        return None


def plugin_path():
    """Absolute path of libdualhex_plugin.so (the engine plugins dualhex.vehicle, dualhex.rigid)."""
    config = _build_config()
    return _first_existing("plugin library", [
        os.environ.get("DUALHEX_PLUGIN_LIB", ""),
        os.path.join(_PKG, "lib", _LIB_NAME),
    ] + ([] if BUNDLED else [
        config.PLUGIN_LIB if config else "",
        os.path.join(build_dir(), "plugin", _LIB_NAME),
    ]))


def models_dir():
    """Absolute path of the folder holding scene.xml, dualhex.xml and the comparison vehicles."""
    return _first_existing("models folder", [
        os.environ.get("DUALHEX_MODELS_DIR", ""),
        os.path.join(_PKG, "share", "models"),
    ] + ([] if BUNDLED else [os.path.join(_CHECKOUT, "models")]))


def scenarios_dir():
    """Absolute path of the folder holding the scenario files (yaw_turn.xml, ...; sweeps/,
    efficiency/). They name their models as ../models/, so they fly from where they are."""
    return _first_existing("scenarios folder", [
        os.environ.get("DUALHEX_SCENARIOS_DIR", ""),
        os.path.join(_PKG, "share", "scenarios"),
    ] + ([] if BUNDLED else [os.path.join(_CHECKOUT, "scenarios")]))


def required_mujoco_version():
    """The MuJoCo version this build of dualhex links (and a wheel requires), from _version.py
    (python/CMakeLists.txt); None where no build made it (a checkout without one)."""
    try:
        return importlib.import_module("dualhex._version").__mujoco_version__
    except ImportError:
        return None


_loaded = None


def load_plugin():
    """Registers the dualhex engine plugins with the `mujoco` bindings (once per process).

    A wheel's `import dualhex` calls it. The plugin library links one libmujoco version: another
    `mujoco` raises ImportError here, naming both, instead of failing inside MuJoCo.
    """
    global _loaded
    path = plugin_path()
    if _loaded is None:
        import mujoco
        required = required_mujoco_version()
        if required is not None and mujoco.__version__ != required:
            raise ImportError(f"dualhex: built against MuJoCo {required}, but `import mujoco` is "
                              f"{mujoco.__version__} ({mujoco.__file__}); "
                              f"install mujoco-core=={required}")
        mujoco.mj_loadPluginLibrary(path)
        _loaded = path
    elif _loaded != path:
        raise RuntimeError(f"dualhex: plugin already loaded from {_loaded}; cannot also load {path}")
    return _loaded


_offsets_lib = None


def _offsets():
    global _offsets_lib
    if _offsets_lib is None:
        import ctypes
        lib = ctypes.CDLL(plugin_path())
        lib.dualhex_plugin_state_offset.restype = ctypes.c_int
        lib.dualhex_plugin_state_offset.argtypes = [ctypes.c_char_p]
        lib.dualhex_plugin_state_names.restype = ctypes.c_char_p
        lib.dualhex_vehicle_plugin_slot.restype = ctypes.c_int
        lib.dualhex_vehicle_plugin_slot.argtypes = []
        _offsets_lib = lib
    return _offsets_lib


def plugin_state_names():
    """{name: size in doubles} of every named part of the dualhex.vehicle instance's plugin_state."""
    text = _offsets().dualhex_plugin_state_names().decode()
    return {name: int(size) for name, size in (line.split() for line in text.splitlines())}


def plugin_state_offset(name):
    """Offset (doubles, from m.plugin_stateadr[instance]) of a named part of the dualhex.vehicle
    instance's plugin_state, e.g. "feedforward.v_W" or "propulsion.esc_integral_A"
    (plugin/include/dualhex/plugin/plugin_state_offsets.h). KeyError for an unknown name."""
    off = _offsets().dualhex_plugin_state_offset(str(name).encode())
    if off < 0:
        raise KeyError(f"dualhex: no plugin_state part {name!r}; known: {', '.join(plugin_state_names())}")
    return off


def plugin_state_size(name):
    """Length in doubles of a named part of the plugin_state (see plugin_state_offset)."""
    sizes = plugin_state_names()
    if name not in sizes:
        raise KeyError(f"dualhex: no plugin_state part {name!r}; known: {', '.join(sizes)}")
    return sizes[name]
