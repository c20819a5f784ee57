"""What gymsim's figure scripts (plot.py, plot_analysis.py) share: the one-line
failure (nothing else reaches stderr), matplotlib on the Agg backend, and writing a PNG
whole (NAME.partial, then renamed, so no half-written figure is left under the real
name)."""
import argparse
import logging
import os
import sys
import warnings


def fail(message, status=1):
    """the one line on stderr, and exit"""
    print(f"gymsim: plot: {' '.join(str(message).splitlines())}", file=sys.stderr)
    sys.exit(status)


# No warning reaches stderr: numpy's about numbers (RuntimeWarning) is an error, since the data
# was checked and a figure drawn from such numbers would be wrong; the others (matplotlib's
# layout and font advice, deprecations) are not the user's problem. Nor does matplotlib's log
# (its font cache, its config folder).
warnings.simplefilter("ignore")
logging.getLogger("matplotlib").addHandler(logging.NullHandler())
logging.getLogger("matplotlib").propagate = False
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    fail(f"needs python3 with matplotlib and numpy (apt-get install python3-matplotlib): {e}", 2)
warnings.simplefilter("error", RuntimeWarning)


class Arguments(argparse.ArgumentParser):
    """argparse, whose errors are the one line"""

    def error(self, message):
        fail(message)


def run_main(main):
    """main(), any failure as the one line: what went wrong, without Python's names for it"""
    try:
        main()
    except KeyboardInterrupt:
        fail("interrupted")
    except OSError as e:
        fail(f"{e.filename}: {e.strerror}" if e.filename else f"{e.strerror or e}")
    except Exception as e:  # one line, whatever went wrong
        fail(f"cannot draw the figures: {e}" if str(e) else "cannot draw the figures (an internal error)")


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
