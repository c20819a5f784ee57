#!/usr/bin/env python3
"""gymsim from Python: a PD law on the joints written in Python, and a basin of attraction.

usage: PYTHONPATH=build/python python3 examples/python_pd_and_basin.py [--grid N] [--out DIR]

1. The gymnast (GRM-I) let go from Table 2's case I, its hip and shoulder held straight by a PD
   law in Python: the arms and legs stay within a few degrees while the chain swings as one.
2. DDFC within 100 N m (ddfc-grm1-case1-fast.xml) swept over a grid of starts (qd2, qd3), 60 s each: the returned
   arrays give the basin, drawn with matplotlib (green: converged, the time to converge).
"""
import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gymsim  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FREE = os.path.join(ROOT, "models", "scenarios", "free-grm1-case1.xml")
DDFC = os.path.join(ROOT, "models", "scenarios", "ddfc-grm1-case1-fast.xml")


def pd_law(kp=400.0, kd=40.0):
    """u_j = -kp q_j - kd qd_j on the actuated joints (q2, q3): hold them straight"""
    def law(t, qpos, qvel):
        return -kp * qpos[1:] - kd * qvel[1:]
    return law


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--grid", type=int, default=7, help="starts per axis of the basin")
    p.add_argument("--out", default="runs/python-example", help="where the figures go")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)

    r = gymsim.run(FREE, duration=10, controller=pd_law())
    t, q, u = r.trajectory["t"], r.trajectory["qpos"], r.trajectory["u"]
    print(f"PD law: largest |q2|, |q3| = {np.degrees(np.abs(q[:, 1:]).max(axis=0))} deg, "
          f"largest |u| = {np.abs(u).max():.1f} N m over {t[-1]:.0f} s")
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    ax[0].plot(t, np.degrees(q[:, 1:]))
    ax[0].set_ylabel("q2, q3 [deg]")
    ax[1].plot(t, u)
    ax[1].set_ylabel("u2, u3 [N m]")
    ax[1].set_xlabel("t [s]")
    fig.savefig(os.path.join(a.out, "pd-law.png"), dpi=120)

    s = gymsim.sweep(DDFC, vary={"initial.qvel.1": (-1, 1, a.grid),
                                 "initial.qvel.2": (2.5, 4, a.grid)}, duration=60, progress=True)
    x, y = s["initial.qvel.1"], s["initial.qvel.2"]
    converged = s["converged"]
    print(f"basin: {converged.sum()} of {len(x)} starts converge within 60 s")
    fig, ax = plt.subplots(figsize=(6, 5))
    ax.scatter(x[~converged], y[~converged], c="lightgrey", marker="x", label="not within 60 s")
    dots = ax.scatter(x[converged], y[converged], c=s["time_to_converge"][converged],
                      cmap="viridis", label="converged")
    fig.colorbar(dots, label="time to converge [s]")
    ax.set_xlabel("qd2(0) [rad/s]")
    ax.set_ylabel("qd3(0) [rad/s]")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=2, frameon=False)
    fig.savefig(os.path.join(a.out, "basin.png"), dpi=120)
    print(f"figures in {a.out}/")


if __name__ == "__main__":
    main()
