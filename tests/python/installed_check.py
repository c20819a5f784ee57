"""Checks of the pip-installed package (tests/pip_test.sh runs it with the venv's python, from a
folder outside the checkout): it imports from the venv, its version is the distribution's, its
models, stubs and py.typed are installed with it, and it runs.

usage: installed_check.py VENV
"""
import importlib.metadata
import os
import pathlib
import sys

import numpy as np

import gymsim

venv = pathlib.Path(sys.argv[1]).resolve()
package = pathlib.Path(gymsim.__file__).resolve().parent
assert venv in package.parents, f"gymsim imported from {package}, not from {venv}"
assert importlib.metadata.version("gymsim") == gymsim.__version__, gymsim.__version__
models = gymsim.models_dir()
assert isinstance(models, pathlib.Path) and models == package / "models", models
for name in ("py.typed", "_gymsim.pyi", "models/gymnast-grm1.xml", "models/scenarios/ddfc-grm2.xml"):
    assert (package / name).exists(), f"{name} is not installed"
r = gymsim.run(models / "scenarios" / "composite-acrobot.xml", duration=1,
               set={"initial.qpos.0": np.float64(0.4)})
assert r.summary["status"] == "ok" and len(r.trajectory["q1"]) > 100, r.summary
sim = gymsim.Sim(models / "scenarios" / "composite-chain4.xml")
sim.step(100)
assert abs(sim.t - 0.1) < 1e-9, sim.t
print(f"installed_check: gymsim {gymsim.__version__} from {package}: ok ({os.getcwd()})")
