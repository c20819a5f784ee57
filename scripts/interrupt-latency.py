#!/usr/bin/env python3
"""How soon Ctrl-C reaches each kind of Python call: SIGINT at given times into the call, the
time from the signal to KeyboardInterrupt.

usage: PYTHONPATH=build/python python3 scripts/interrupt-latency.py [--at S ...] [JOB ...]

Jobs: design (a DDFC scenario's design and run), auto (the automatic DDFC design), shoot (a grid
search), composite (a 4-link run), linearize, sweep (automatic designs on 2 threads), render and
stick (with an automatic design); all of them without JOB. Prints one line per job and time:
whether the call was interrupted (or had finished before the signal) and the latency [ms].
"""
import argparse
import os
import signal
import sys
import threading
import time

import numpy as np  # noqa: F401  (imported before any signal: numpy's import is not reentrant)

import gymsim

ROOT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "models")
SCENARIOS = os.path.join(ROOT, "scenarios")
CASE1 = os.path.join(SCENARIOS, "ddfc-grm1-case1.xml")
GRM1 = os.path.join(ROOT, "gymnast-grm1.xml")
AUTO = {"ddfc.design": "auto"}


def jobs(out):
    x0 = gymsim.shoot(GRM1, 7.483, guess=[-0.278, 4.383])["x0"]
    return {
        "design": lambda: gymsim.run(CASE1, duration=1e6),
        "auto": lambda: gymsim.run(CASE1, duration=1e6, set=AUTO),
        "shoot": lambda: gymsim.shoot(os.path.join(ROOT, "chain4.xml"), 7.5),
        "composite": lambda: gymsim.run(os.path.join(SCENARIOS, "composite-chain4.xml"),
                                        duration=1e6),
        "linearize": lambda: [gymsim.linearize(GRM1, x0) for _ in range(100)],
        "sweep": lambda: gymsim.sweep(CASE1, vary={"initial.qvel.1": (-1, 1, 4)}, set=AUTO,
                                      threads=2),
        "render": lambda: gymsim.render(CASE1, os.path.join(out, "r.mp4"), set=AUTO),
        "stick": lambda: gymsim.stick(CASE1, os.path.join(out, "s.png"), set=AUTO),
    }


def latency(job, at):
    """(interrupted, ms from the signal to the exception; None when the job ended first)"""
    sent = []

    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(at, interrupt)
    timer.start()
    try:
        job()
        interrupted = False
    except KeyboardInterrupt:
        interrupted = True
    end = time.perf_counter()
    timer.cancel()
    try:
        timer.join()
        time.sleep(0.05)  # a signal sent as the job ended arrives here
    except KeyboardInterrupt:
        pass
    return interrupted, (end - sent[0]) * 1000 if sent and interrupted else None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("jobs", nargs="*", help="the jobs to time (default: all)")
    parser.add_argument("--at", type=float, nargs="+", default=[0.05, 0.3, 1.0],
                        help="seconds into each call to send SIGINT")
    parser.add_argument("--out", default="/tmp", help="folder for render's and stick's files")
    args = parser.parse_args()
    table = jobs(args.out)
    unknown = [j for j in args.jobs if j not in table]
    if unknown:
        sys.exit(f"interrupt-latency: unknown job {unknown[0]} (jobs: {', '.join(table)})")
    for name in args.jobs or table:
        for at in args.at:
            interrupted, ms = latency(table[name], at)
            result = f"interrupted after {ms:.1f} ms" if interrupted else "finished first"
            print(f"{name:10s} SIGINT at {at:5.2f} s: {result}", flush=True)


if __name__ == "__main__":
    main()
