"""A private X display for the tests that open windows (the viewer's): Xvfb picks a free display
number itself (-displayfd) and writes it when it is ready. Standard library only, so that the
wheel test's fresh environment can load it by path (tests/install/wheel_check.py)."""
import contextlib
import os
import shutil
import subprocess


@contextlib.contextmanager
def virtual_display():
    """Yields the display name (":N") of a fresh Xvfb; RuntimeError when there is none."""
    exe = shutil.which("Xvfb")
    if exe is None:
        raise RuntimeError("Xvfb not found: scripts/setup.sh installs Debian's xvfb")
    read, write = os.pipe()
    proc = subprocess.Popen([exe, "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                            pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write)
    with os.fdopen(read) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        raise RuntimeError(f"Xvfb did not start: {proc.stderr.read().decode(errors='replace')}")
    try:
        yield f":{number}"
    finally:
        proc.terminate()
        proc.wait(timeout=10)
