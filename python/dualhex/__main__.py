"""`python -m dualhex`: where the installed files are (for scripts that use only `mujoco`).

  python -m dualhex --models      the folder of scene.xml and dualhex.xml (dualhex.models_dir())
  python -m dualhex --scenarios   the scenario files (dualhex.scenarios_dir())
  python -m dualhex --plugin      libdualhex_plugin.so (dualhex.plugin_path())
  python -m dualhex               all three, and the versions

  python -m mujoco.viewer --mjcf="$(python -m dualhex --models)/scene.xml"
"""

import argparse
import sys

from . import _paths


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m dualhex",
                                     description="Print where dualhex's installed files are.")
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--models", action="store_true", help="the models folder (scene.xml, dualhex.xml)")
    group.add_argument("--scenarios", action="store_true", help="the scenarios folder")
    group.add_argument("--plugin", action="store_true", help="the engine plugin library")
    args = parser.parse_args(argv)
    try:
        if args.models:
            print(_paths.models_dir())
        elif args.scenarios:
            print(_paths.scenarios_dir())
        elif args.plugin:
            print(_paths.plugin_path())
        else:
            import dualhex
            try:
                versions = f"dualhex {dualhex.__version__} (MuJoCo {dualhex.__mujoco_version__})"
            except AttributeError:
                versions = "dualhex (no build: no version)"
            print(versions)
            print(f"models: {_paths.models_dir()}")
            print(f"scenarios: {_paths.scenarios_dir()}")
            print(f"plugin: {_paths.plugin_path()}")
    except FileNotFoundError as e:
        print(e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
