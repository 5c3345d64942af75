"""The entry point `mujoco.plugins` of the dualhex wheel (pyproject.toml [project.entry-points]).

`import mujoco` (4.0.1, mujoco/__init__.py `_load_all_bundled_plugins`) calls every entry point
of that group, as its last statement: so, with the wheel installed, a script that imports only
mujoco loads models/scene.xml (the path: `python -m dualhex --models`, dualhex.models_dir()).

It runs while `mujoco` is still being imported, after everything load_plugin() uses of it
(__version__, mj_loadPluginLibrary) is defined: importing this module imports the package
dualhex, whose wheel form already loads the plugin (dualhex/__init__.py); load() only makes sure.
MuJoCo turns an exception here into a RuntimeWarning "Failed to load mujoco plugin entry point
dualhex: ..." (and the model then fails with "plugin dualhex.vehicle not found").
"""

from . import _paths


def load():
    """Registers dualhex.vehicle and dualhex.rigid with mujoco (once per process; _paths.load_plugin)."""
    return _paths.load_plugin()
