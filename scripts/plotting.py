"""What the dualhex plot scripts share: the Agg backend, the resolution, atomic PNG writes."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 110


def save(fig, path):
    """Write fig to path atomically (temporary name, then rename), and print the path."""
    base = path[: -len(".png")] if path.endswith(".png") else path
    tmp = "%s.tmp-%d.png" % (base, os.getpid())
    try:
        fig.savefig(tmp, dpi=DPI)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)
    print(path)
