"""gymsim: simulation and control of underactuated link chains on MuJoCo 2.2.

The command line's library, for Python: each function takes what its ``gymsim``
subcommand takes, as keyword arguments, and returns numpy arrays and dicts
instead of files.

    import gymsim
    scenario = gymsim.models_dir() / "scenarios" / "free-grm1-case1.xml"
    r = gymsim.run(scenario, duration=20)
    r.summary["energy_end"], r.trajectory["q1"], r.sections["step_norm"][-1]

    def pd(t, qpos, qvel):                  # a control law written in Python
        return -50 * qpos[1:] - 5 * qvel[1:]
    gymsim.run(scenario, duration=5, controller=pd)

    sim = gymsim.Sim(scenario)                # your own loop, the scenario's controller
    while not sim.converged and sim.t < 60:
        sim.step(100)

A model or scenario is a path (str, bytes, os.PathLike) or MJCF text (a string
that starts with "<", such as genmodel returns; its includes are found from the
working directory). Errors are Python exceptions with one-line messages:
TypeError and ValueError (bad input), FileNotFoundError (a missing file),
gymsim.Diverged, gymsim.Stopped, gymsim.Escaped (a run that did not end ok; its
result is the exception's .result). The GIL is released while C++ runs, and
Ctrl-C stops any call within milliseconds.
"""
import ast
import contextlib
import inspect
import math
import numbers
import os
import pathlib
import tempfile
from collections.abc import Mapping, Sequence
from typing import Any, Callable, Dict, Iterator, Optional, Union

import numpy as np

from . import _gymsim
from ._gymsim import Diverged, Escaped, RunError, Stopped, max_threads  # noqa: F401

__version__: str = _gymsim.__version__

__all__ = ["run", "design", "shoot", "linearize", "lyapunov", "genmodel", "sweep", "render", "stick",
           "Sim", "models_dir", "max_threads", "RunError", "Diverged", "Stopped", "Escaped",
           "__version__"]

#: what a model or scenario argument takes: a path, or MJCF text starting with "<"
Source = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]


def models_dir() -> pathlib.Path:
    """The folder of the shipped models: robots, and scenarios/ (a pathlib.Path)."""
    installed = pathlib.Path(__file__).resolve().parent / "models"
    return installed if installed.is_dir() else pathlib.Path(_gymsim._source_models_dir)


def _doc(function) -> str:
    """The C++ function's help without pybind11's signature line (inspect.signature has it)."""
    text = function.__doc__ or ""
    return text.split("\n", 1)[1].lstrip("\n") if text.startswith(function.__name__ + "(") else text


@contextlib.contextmanager
def _source_file(value: Any, name: str) -> Iterator[str]:
    """A model or scenario argument as a file name: a path as it is, MJCF text in a temporary
    file of the working directory (so that its includes resolve from there), removed after."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if isinstance(value, bytes):
        value = value.decode() if value.lstrip().startswith(b"<") else os.fsdecode(value)
    if not isinstance(value, str):
        raise TypeError(f"{name} must be a path (str, bytes, os.PathLike) or MJCF text, "
                        f"not {type(value).__name__}")
    if not value.lstrip().startswith("<"):
        yield value
        return
    fd, path = tempfile.mkstemp(prefix=".gymsim-text-", suffix=".xml", dir=os.getcwd())
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(value)
        yield path
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.remove(path)


def _number(key: str, value: Any) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"set[{key!r}]: {value!r} (of type {type(value).__name__}) in a "
                        f"sequence: expected numbers only")
    return float(value)


def _set_value(key: str, value: Any) -> Union[str, bool, float, list]:
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value.item()
    if isinstance(value, (str, bool, np.bool_)):
        return value if isinstance(value, str) else bool(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, np.ndarray):
        if value.ndim != 1:
            raise ValueError(f"set[{key!r}]: an array of shape {value.shape}: expected a number "
                             f"or a 1-d sequence of numbers")
        return [_number(key, v) for v in value.tolist()]
    if isinstance(value, Sequence):
        return [_number(key, v) for v in value]
    raise TypeError(f"set[{key!r}]: {value!r} is of type {type(value).__name__}: expected a "
                    f"number, a bool, a string or a sequence of numbers")


def _overrides(set: Optional[Mapping], name: str = "set") -> Optional[Dict[str, Any]]:
    if set is None:
        return None
    if not isinstance(set, Mapping):
        raise TypeError(f"{name} must be a dict {{parameter name: value}}, not {type(set).__name__}")
    out = {}
    for key, value in set.items():
        if not isinstance(key, str):
            raise TypeError(f"{name}: the key {key!r} is a {type(key).__name__}: expected a "
                            f"parameter name (str)")
        out[key] = _set_value(key, value)
    return out


class Trajectory(dict):
    """The run's samples: numpy arrays t, qpos (N, n), qvel (N, n), u (N, n-1), revolutions,
    (u_cmd), and the CSV's named columns q1.., qd1.., u2.. (u_cmd2..). The section joint (q1 by
    default) is wrapped: 2 pi is taken out of it at each section crossing (revolutions counts
    them; unwrap=True adds them back). Rows fall on every located crossing as well as every
    sample interval."""

    def to_pandas(self):
        """The named columns as a pandas DataFrame (pandas must be importable)."""
        import pandas  # noqa: PLC0415 (optional dependency)
        return pandas.DataFrame({k: v for k, v in self.items() if np.ndim(v) == 1})


def _trajectory(raw: dict, section_joint: int, unwrap: bool) -> Trajectory:
    t = Trajectory(raw)
    if unwrap and len(t["t"]):
        qpos = t["qpos"].copy()
        qpos[:, section_joint] += 2 * math.pi * t["revolutions"]
        t["qpos"] = qpos
    for name, columns in (("q", "qpos"), ("qd", "qvel")):
        for j in range(t[columns].shape[1]):
            t[f"{name}{j + 1}"] = t[columns][:, j]
    for name, columns in (("u", "u"), ("u_cmd", "u_cmd")):
        if columns in t:
            for j in range(t[columns].shape[1]):
                t[f"{name}{j + 2}"] = t[columns][:, j]
    return t


class Result:
    """What run returns: .summary (summary.json's dict), .trajectory (a Trajectory: arrays and
    named columns), .sections (the crossings, as sections.csv: a dict of arrays)."""

    def __init__(self, raw, unwrap: bool):
        self.summary: dict = raw.summary
        joint = int(self.summary.get("settings", {}).get("section.joint", 0))
        self.trajectory: Trajectory = _trajectory(raw.trajectory, joint, unwrap)
        self.sections: dict = raw.sections

    def to_pandas(self):
        """The trajectory's named columns as a pandas DataFrame."""
        return self.trajectory.to_pandas()

    def __repr__(self) -> str:
        s = self.summary
        return (f"<gymsim.Result {s.get('scenario')}: {s.get('status')}, "
                f"converged={s.get('converged')}, duration={s.get('duration')} s>")


def _signature(function, positional: int, extra=()) -> inspect.Signature:
    """The C++ function's signature (pybind11 writes it as the first line of its help), with
    the arguments after the first `positional` keyword-only and Python's types for paths,
    overrides and laws; `extra` parameters of the Python side appended."""
    head = function.__doc__.split("\n", 1)[0]
    params_text, returns = head[head.index("("):].rsplit(" -> ", 1)
    args = ast.parse(f"def f{params_text}: pass").body[0].args
    defaults = [None] * (len(args.args) - len(args.defaults)) + list(args.defaults)
    params = []
    for i, (a, d) in enumerate(zip(args.args, defaults)):
        kind = (inspect.Parameter.POSITIONAL_OR_KEYWORD if i < positional
                else inspect.Parameter.KEYWORD_ONLY)
        annotation = _ANNOTATIONS.get(a.arg, ast.unparse(a.annotation))
        default = inspect.Parameter.empty if d is None else ast.literal_eval(d)
        params.append(inspect.Parameter(a.arg, kind, default=default, annotation=annotation))
    params.extend(extra)
    return inspect.Signature(params, return_annotation=_RETURNS.get(function.__name__, returns))


_ANNOTATIONS = {"scenario": "Source", "model": "Source", "compare": "Optional[Source]",
                "set": "Optional[Mapping[str, Any]]", "compare_set": "Optional[Mapping[str, Any]]",
                "controller": "Optional[Callable]", "out": "Union[str, os.PathLike]",
                "path": "Optional[Union[str, os.PathLike]]", "state": "Sequence[float]",
                "guess": "Optional[Sequence[float]]", "vary": "Mapping[str, tuple]",
                "links": "Sequence[Sequence[float]]"}
_RETURNS = {"run": "Result", "design": "dict", "shoot": "dict", "linearize": "dict", "lyapunov": "dict",
            "render": "dict", "stick": "dict"}
_SOURCES = ("scenario", "model", "compare")
_OVERRIDES = ("set", "compare_set")
_PATHS = ("out", "path", "snapshot")


def _call(name: str, signature: inspect.Signature, args, kwargs):
    """The C++ function `name` with the arguments bound to `signature` (a wrong or missing one
    is Python's own TypeError), its paths, MJCF texts and overrides converted."""
    arguments = signature.bind(*args, **kwargs).arguments
    with contextlib.ExitStack() as stack:
        for key in _SOURCES:
            if arguments.get(key) is not None:
                arguments[key] = stack.enter_context(_source_file(arguments[key], key))
        for key in _OVERRIDES:
            if key in arguments:
                arguments[key] = _overrides(arguments[key], key)
        for key in _PATHS:
            if arguments.get(key) is not None:
                arguments[key] = os.fsdecode(os.fspath(arguments[key]))
        if name == "sweep" and not isinstance(arguments.get("vary"), Mapping):
            raise TypeError(f"vary must be a dict {{name: (lo, hi, n)}}, "
                            f"not {type(arguments.get('vary')).__name__}")
        return getattr(_gymsim, name)(**arguments)


def _function(name: str, positional: int, convert: Callable[[Any], Any] = lambda r: r):
    """The public function `name`: the C++ one's signature, help and arguments converted (_call),
    its answer passed through `convert`."""
    signature = _signature(getattr(_gymsim, name), positional)

    def call(*args, **kwargs):
        return convert(_call(name, signature, args, kwargs))

    call.__name__ = call.__qualname__ = name
    call.__signature__ = signature
    call.__doc__ = _doc(getattr(_gymsim, name))
    return call


_COMPLEX = ("spectrum", "spectrum_section", "eigenvalues", "poles", "multipliers")


def _arrays(value: Any, key: str = "") -> Any:
    """JSON as arrays: lists of numbers (and of equal rows) as float arrays, the [re, im] pairs
    of a spectrum (a key ending in one of _COMPLEX) as a complex array."""
    if isinstance(value, dict):
        return {k: _arrays(v, k) for k, v in value.items()}
    if not isinstance(value, list) or not value:
        return value
    numbers_only = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    rows = all(isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v)
               for v in value) and len({len(v) for v in value}) == 1
    if rows and key.endswith(_COMPLEX) and len(value[0]) == 2:
        return np.array([complex(re, im) for re, im in value])
    if numbers_only or rows:
        return np.array(value, dtype=float)
    return [_arrays(v, key) for v in value]


design = _function("design", 1, _arrays)
shoot = _function("shoot", 2)
linearize = _function("linearize", 2)
lyapunov = _function("lyapunov", 2)
genmodel = _function("genmodel", 2)
sweep = _function("sweep", 2)
render = _function("render", 2)
stick = _function("stick", 2)

_RUN_CPP = _signature(_gymsim.run, 1)
_RUN = _signature(_gymsim.run, 1, [inspect.Parameter(
    "unwrap", inspect.Parameter.KEYWORD_ONLY, default=False, annotation="bool")])


def run(*args, **kwargs) -> Result:
    arguments = _RUN.bind(*args, **kwargs).arguments
    unwrap = bool(arguments.pop("unwrap", False))
    try:
        raw = _call("run", _RUN_CPP, (), arguments)
    except RunError as e:
        e.result = Result(e.result, unwrap)
        raise
    return Result(raw, unwrap)


run.__signature__ = _RUN
run.__doc__ = _doc(_gymsim.run).replace(
    "\nReturns an object", "  unwrap        True: the section joint (q1) with its 2 pi turns "
    "added back\n\nReturns a gymsim.Result, an object", 1)


class Sim(_gymsim.Sim):
    """A scenario stepped from Python with its own controller, as a program's own loop steps it
    with gymsim::EmbeddedController in C++: MuJoCo's mj_step, the controller's input written
    before each step (a section law's pulses start at the first step after their crossing, in
    whole steps). Sim(scenario, set={...}); step(n) takes n model steps; t, qpos, qvel, ctrl
    (numpy copies), converged, step_norm, sections, timestep, summary() as run's."""

    def __init__(self, scenario: Source, *, set: Optional[Mapping] = None):
        with _source_file(scenario, "scenario") as path:
            super().__init__(path, set=_overrides(set))
