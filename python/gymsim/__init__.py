"""gymsim: simulation and control of underactuated link chains on MuJoCo 2.2.

The command line's library, for Python: every function takes the arguments its
``gymsim`` subcommand takes (help(gymsim.run) lists them with the same texts as
``gymsim run --help``) and returns numpy arrays and dicts instead of files.

    import gymsim
    r = gymsim.run("models/scenarios/free-grm1-case1.xml", duration=20)
    r.summary["energy_end"], r.trajectory["qpos"].shape, r.sections["step_norm"][-1]

    def pd(t, qpos, qvel):                  # a control law written in Python
        return -50 * qpos[1:] - 5 * qvel[1:]
    gymsim.run("models/scenarios/free-grm1-case1.xml", duration=5, controller=pd)

Errors are Python exceptions with the command line's one-line messages:
ValueError (bad input), FileNotFoundError (a missing file), gymsim.Diverged,
gymsim.Stopped, gymsim.Escaped (a run that did not end ok; its result is the
exception's .result). The GIL is released while C++ runs; Ctrl-C stops a run.
"""
from ._gymsim import __version__  # noqa: F401
from ._gymsim import (Diverged, Escaped, RunError, Stopped, genmodel, linearize, lyapunov,
                      max_threads, render, run, shoot, stick, sweep)

__all__ = ["run", "shoot", "linearize", "lyapunov", "genmodel", "sweep", "render", "stick",
           "max_threads", "RunError", "Diverged", "Stopped", "Escaped"]
