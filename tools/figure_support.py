"""What gymsim's figure scripts (plot.py, plot_analysis.py) share: the one-line
failure, matplotlib on the Agg backend, and writing a PNG whole (NAME.partial,
then renamed, so no half-written figure is left under the real name)."""
import os
import sys


def fail(message, status=1):
    print(f"gymsim: plot: {message}", file=sys.stderr)
    sys.exit(status)


try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    fail(f"needs python3 with matplotlib and numpy (apt-get install python3-matplotlib): {e}", 2)


def save_png(fig, path):
    partial = path + ".partial"
    try:
        fig.savefig(partial, format="png", dpi=110)
    except OSError as e:
        if os.path.exists(partial):
            os.remove(partial)
        fail(f"cannot write {path}: {e.strerror}")
    finally:
        plt.close(fig)
    os.replace(partial, path)
