#!/usr/bin/env python3
"""What a control law written in Python costs, against the same work in C++, in one run.

usage: PYTHONPATH=build/python python3 scripts/bench-python.py [--duration S] [--repeat N]

Prints JSON: steps per second (summary steps / wall_seconds, the best of N runs) of
  per_step:    a joint PD law in Python (called at every 1 ms step) against controller=joint_pd, the
               same law in C++, on the free GRM-I scenario;
  per_section: a delayed-feedback law in Python (called once a revolution, answering with a
               5 ms pulse) against the C++ DDFC run of ddfc-grm1-case1.xml,
and the ratio Python / C++ of each (the per-section target is >= 0.9).
"""
import argparse
import json
import os

import numpy as np

import gymsim

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FREE = os.path.join(ROOT, "models", "scenarios", "free-grm1-case1.xml")
DDFC = os.path.join(ROOT, "models", "scenarios", "ddfc-grm1-case1.xml")


def pd(t, qpos, qvel):
    return -40.0 * qpos[1:] - 4.0 * qvel[1:]


class DelayedFeedback:
    """u(k) = K (x(k) - x(k-1)), clipped, held 5 ms: DDFC's arithmetic, with a small K"""

    def __init__(self):
        self.K = 1e-3 * np.random.default_rng(1).standard_normal((2, 6))
        self.previous = None

    def section(self, k, t, qpos, qvel):
        x = np.concatenate([qpos, qvel])
        previous, self.previous = self.previous, x
        if previous is None:
            return None
        return np.clip(self.K @ (x - previous), -1.0, 1.0), 0.005


def steps_per_second(repeat, scenario, duration, controller=None, set=None):
    best = 0.0
    for _ in range(repeat):
        law = controller() if isinstance(controller, type) else controller
        s = gymsim.run(scenario, duration=duration, controller=law, set=set).summary
        best = max(best, s["steps"] / s["wall_seconds"])
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--duration", type=float, default=60, help="simulated seconds per run")
    p.add_argument("--repeat", type=int, default=3, help="runs per measurement (the best counts)")
    a = p.parse_args()
    step_py = steps_per_second(a.repeat, FREE, a.duration, pd)
    step_cc = steps_per_second(a.repeat, FREE, a.duration, None,
                               {"controller": "joint_pd", "joint_pd.kp": 40.0, "joint_pd.kd": 4.0})
    section_py = steps_per_second(a.repeat, DDFC, a.duration, DelayedFeedback)
    section_cc = steps_per_second(a.repeat, DDFC, a.duration)
    print(json.dumps({
        "per_step": {"python_steps_per_second": step_py, "cpp_steps_per_second": step_cc,
                     "ratio": step_py / step_cc},
        "per_section": {"python_steps_per_second": section_py,
                        "cpp_ddfc_steps_per_second": section_cc,
                        "ratio": section_py / section_cc, "target": 0.9},
        "duration": a.duration, "repeat": a.repeat}, indent=2))


if __name__ == "__main__":
    main()
