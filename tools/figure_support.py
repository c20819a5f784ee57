"""What gymsim's figure scripts (plot.py, plot_analysis.py) share: the one-line
failure (nothing else reaches stderr), matplotlib on the Agg backend, writing a PNG
whole (under a temporary name, then renamed, so no half-written figure is left under the
real name) and publishing a folder of figures whole (drawn into a temporary folder next to
it, then swapped in)."""
import argparse
import contextlib
import ctypes
import errno
import logging
import os
import random
import re
import secrets
import shutil
import signal
import socket
import stat
import sys
import time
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
    """main(), any failure as the one line: what went wrong, without Python's names for it
    (SIGTERM too, so that temporaries are removed on the way out)"""
    signal.signal(signal.SIGTERM, lambda signum, frame: fail("terminated"))
    try:
        main()
    except KeyboardInterrupt:
        fail("interrupted")
    except OSError as e:
        fail(f"{e.filename}: {e.strerror}" if e.filename else f"{e.strerror or e}")
    except Exception as e:  # one line, whatever went wrong
        fail(f"cannot draw the figures: {e}" if str(e) else "cannot draw the figures (an internal error)")


def write_png(fig, path, name=None):
    """fig as a PNG at path, then closed; a failure names the file `name` (default path)"""
    try:
        fig.savefig(path, format="png", dpi=110)
    except OSError as e:
        fail(f"cannot write {name or path}: {e.strerror}")
    finally:
        plt.close(fig)


def save_png(fig, path):
    """fig as a PNG at path, whole: written under a temporary name of this writer's own
    (temporary_name below), then renamed"""
    if os.path.isdir(path):
        fail(f"cannot write {path}: it is a directory")
    remove_stale(path)
    partial = temporary_name(path)
    try:
        write_png(fig, partial, path)
    except SystemExit:
        remove(partial)
        raise
    os.replace(partial, path)


# A folder of figures is published whole: drawn into NAME.HOST.PID.HEX8.partial next to it
# (the name every gymsim writer gives its temporaries, so a later one can tell a stale one: this
# host, a process that is gone), then swapped in.

def temporary_name(target):
    """a new NAME.HOST.PID.HEX8.partial next to target"""
    parent, name = os.path.split(target)
    host, pid = socket.gethostname(), os.getpid()
    return os.path.join(parent, f"{name}.{host}.{pid}.{secrets.token_hex(4)}.partial")


def alive(pid):
    """whether process pid exists (someone else's counts)"""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (OSError, OverflowError):
        return True
    return True


def remove(path):
    """path (a file or a folder tree) gone; what another process removed first is fine"""
    def gone_already(function, p, exc_info):
        if not issubclass(exc_info[0], FileNotFoundError):
            raise exc_info[1]

    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path, onerror=gone_already)
    else:
        with contextlib.suppress(FileNotFoundError):
            os.remove(path)


def remove_stale(target):
    """the temporaries of target left by processes of this host that are gone"""
    parent, name = os.path.split(target)
    parent = parent or "."  # a name in the working folder
    stale = re.compile(re.escape(f"{name}.{socket.gethostname()}.") + r"(\d+)\.[0-9a-f]{8}\.partial")
    for entry in os.listdir(parent):
        m = stale.fullmatch(entry)
        if m and not alive(int(m.group(1))):
            remove(os.path.join(parent, entry))


def check_replaceable(target, names):
    """refuses a target that is not a folder of the figures named (or their temporaries), as
    publishing replaces it whole (what vanishes meanwhile, replaced by another writer, is fine)"""
    with contextlib.suppress(FileNotFoundError):
        if not stat.S_ISDIR(os.lstat(target).st_mode):
            fail(f"{target} is not a directory (the figures go into a directory of their own)")
        temporary = re.compile(r"(.+)\.[^/]+\.\d+\.[0-9a-f]{8}\.partial")
        for entry in sorted(os.listdir(target)):
            m = temporary.fullmatch(entry)
            named = entry in names or (m is not None and m.group(1) in names)
            if not (named and regular_file(os.path.join(target, entry))):
                fail(f"{target} holds '{entry}', which gymsim plot did not write: it replaces only "
                     "a directory of its own figures (" + ", ".join(names) + ")")


def regular_file(path):
    """whether path is a regular file (not a link), or gone meanwhile"""
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except FileNotFoundError:
        return True


RENAME_EXCHANGE = 2  # renameat2's flag, <linux/fs.h>
AT_FDCWD = -100


def exchange(a, b):
    """swaps a and b in one step (Linux renameat2); False where the system cannot"""
    renameat2 = getattr(ctypes.CDLL(None, use_errno=True), "renameat2", None)
    if renameat2 is None:
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(AT_FDCWD, os.fsencode(a), AT_FDCWD, os.fsencode(b), RENAME_EXCHANGE) == 0:
        return True
    e = ctypes.get_errno()
    if e in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(e, os.strerror(e), b)


def renamed(src, dst):
    """os.rename; False when dst is a folder that is not empty"""
    try:
        os.rename(src, dst)
    except OSError as e:
        if e.errno in (errno.EEXIST, errno.ENOTEMPTY):
            return False
        raise
    return True


def publish(tmp, target, names, attempts=10):
    """tmp becomes target in one step: renamed when target is new, else exchanged with it (tmp
    then holds the old figures). Where the filesystem cannot exchange, the old figures go aside
    under a temporary name first; tried again when another writer got in between."""
    aside = []
    try:
        for attempt in range(attempts):
            if renamed(tmp, target):
                return
            with contextlib.suppress(FileNotFoundError):  # another writer moved it meanwhile
                check_replaceable(target, names)
                if exchange(tmp, target):
                    return
                aside.append(temporary_name(target))
                os.rename(target, aside[-1])
                if renamed(tmp, target):
                    return
            time.sleep(random.uniform(0, 0.01 * (attempt + 1)))  # other writers got in between
        fail(f"cannot replace {target}: other processes keep replacing it")
    finally:
        for old in aside:
            remove(old)


@contextlib.contextmanager
def figure_set(target, names):
    """a new temporary folder next to target to draw into, published as target when the block
    ends without an error; removed in any case (by then it holds target's old figures, if any)"""
    parent = os.path.dirname(target)
    try:
        os.makedirs(parent, exist_ok=True)
        check_replaceable(target, names)
        remove_stale(target)
        tmp = temporary_name(target)
        os.mkdir(tmp)
    except OSError as e:
        fail(f"cannot write {target}: {e.strerror}")
    try:
        yield tmp
        publish(tmp, target, names)
    finally:
        remove(tmp)
