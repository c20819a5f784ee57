#!/usr/bin/env python3
"""The class study: gymsim's controllers, with their defaults only, on random robots of the
classes a user makes (not the papers' four).

usage: scripts/robot-classes.py [--class NAME]... [--robots N] [--seed S] [--jobs J]
                                [--build DIR] [--json FILE] [--keep DIR] [--check]

Classes (what --class takes; all by default):
  gymnast       gymnasts near GRM-I: per link, mass x U(0.7, 1.3), length x U(0.85, 1.15),
                joint-to-centre-of-mass fraction x U(0.85, 1.15), inertia scaled with m l^2.
                The start is placed relative to the robot's own straight-body orbit at
                qd1 = 7.5 (gymsim shoot; where there is none, at the nearest qd1 its error
                names) as paper 1's Table 2 case I start is placed relative to its orbit: q2, q3 + (0.1, 0.2) rad, qd - (0.8, -0.5, 1.2) rad/s. The run:
                controller=ddfc, ddfc.design=auto, ddfc.u_max=100, 300 s.
  gymnast-near  the same robots from 0.02 times that offset.
  chain         chains of 2-6 rods: m U(0.5, 2) kg, l U(0.3, 0.8) m, centre of mass at
                U(0.4, 0.6) l, I = m l^2 / 12, a passive pivot; each joint U(-0.1, 0.1) rad
                off upright, at rest. The run: controller=composite, 60 s.
  chain-wide    the same chains from U(-0.3, 0.3) rad.

A run converged when its own criterion held at the end (DDFC: step_norm < 1e-6 at the last
crossings; composite control: |q - q*|, |qd| < 1e-2); its time is the summary's
time_to_converge. Prints, per class, converged / median / 90th percentile / max time / max |u|
and the runs that did not converge by cause (the run's status and message, or the design's
refusal). Robots and starts come from the seed alone: the same seed, the same table.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# paper 1, Table 1 (GRM-I): m [kg], I [kg m^2], l [m], a [m]
GRM1 = [(6.06, 0.193, 0.593, 0.299), (33.4, 1.8, 0.602, 0.245), (20.7, 1.56, 0.879, 0.377)]
CASE1_OFFSET = (0.1, 0.2, -0.8, 0.5, -1.2)  # q2, q3, qd1, qd2, qd3 from the orbit (Table 2)
ORBIT_QD1 = 7.5
CLASSES = {
    "gymnast": dict(duration=300, offset=1.0),
    "gymnast-near": dict(duration=300, offset=0.02),
    "chain": dict(duration=60, spread=0.1),
    "chain-wide": dict(duration=60, spread=0.3),
}
# issue 24's targets per class (what --check holds the table to): the least fraction converged
# and the largest median time to converge [s] (None: no bound)
TARGETS = {
    "gymnast": (0.95, 60.0),
    "gymnast-near": (1.0, None),
    "chain": (0.95, 20.0),
    "chain-wide": (0.80, None),
}


def gymnast_links(rng):
    links = []
    for m, inertia, l, a in GRM1:
        fm, fl, fa = rng.uniform(0.7, 1.3), rng.uniform(0.85, 1.15), rng.uniform(0.85, 1.15)
        links.append((m * fm, inertia * fm * fl * fl, l * fl, min(a * fl * fa, l * fl)))
    return links


def chain_links(rng):
    links = []
    for _ in range(rng.randint(2, 6)):
        m, l = rng.uniform(0.5, 2.0), rng.uniform(0.3, 0.8)
        links.append((m, m * l * l / 12, l, rng.uniform(0.4, 0.6) * l))
    return links


def robots(name, count, seed):
    """(index, links, start rng seed) of each robot of the class; near/wide share the robots"""
    base = name.split("-")[0]
    rng = random.Random(f"{base}:{seed}")
    for i in range(count):
        links = gymnast_links(rng) if base == "gymnast" else chain_links(rng)
        yield i, links, rng.randrange(2**32)


def run_gymnast(gymsim, path, links, start_seed, spec):
    try:
        orbit = gymsim.shoot(path, ORBIT_QD1)
    except (ValueError, RuntimeError) as e:
        # as a user would: shoot again at the nearest qd1 the one-line error names
        nearest = re.search(r"the nearest qd1 with one is ([-0-9.e+]+) rad/s", str(e))
        if not nearest:
            return {"cause": "no orbit: " + str(e)}
        try:
            orbit = gymsim.shoot(path, float(nearest.group(1)))
        except (ValueError, RuntimeError) as e2:
            return {"cause": "no orbit: " + str(e2)}
    x0 = list(orbit["x0"])
    off = [spec["offset"] * d for d in CASE1_OFFSET]
    qpos = [x0[0], x0[1] + off[0], x0[2] + off[1]]
    qvel = [x0[3] + off[2], x0[4] + off[3], x0[5] + off[4]]
    sets = {"controller": "ddfc", "ddfc.design": "auto", "ddfc.u_max": 100,
            "initial.qpos": qpos, "initial.qvel": qvel}
    return run(gymsim, path, sets, spec["duration"])


def run_chain(gymsim, path, links, start_seed, spec):
    rng = random.Random(start_seed)
    n = len(links)
    qpos = [rng.uniform(-spec["spread"], spec["spread"]) for _ in range(n)]
    sets = {"controller": "composite", "initial.qpos": qpos, "initial.qvel": [0.0] * n}
    return run(gymsim, path, sets, spec["duration"])


def run(gymsim, path, sets, duration):
    try:
        s = gymsim.run(path, duration=duration, set=sets).summary
    except gymsim.RunError as e:
        s = e.result.summary
    except (ValueError, RuntimeError) as e:
        return {"cause": "refused: " + str(e)[:160]}
    out = {"converged": bool(s["converged"]), "time": s["time_to_converge"],
           "max_abs_u": s["max_abs_u"], "status": s["status"], "summary": s, "sets": sets}
    if not out["converged"]:
        c = s.get("controller_summary", {})
        if s["status"] != "ok":
            out["cause"] = s["status"] + ": " + s.get("message", "")[:120]
        elif c.get("singular"):
            out["cause"] = "met a singular point"
        else:
            out["cause"] = f"not converged in {duration:g} s (step_norm {s['step_norm']})"
    return out


def one(job):
    build, name, index, links, start_seed, work = job
    sys.path.insert(0, os.path.join(build, "python"))
    import gymsim
    spec = CLASSES[name]
    base = name.split("-")[0]
    path = os.path.join(work, f"{base}-{index}.xml")
    if not os.path.exists(path):
        gymsim.genmodel([list(l) for l in links], "gymnast" if base == "gymnast" else "chain",
                        path=path + ".tmp")
        os.replace(path + ".tmp", path)
    runner = run_gymnast if base == "gymnast" else run_chain
    result = runner(gymsim, path, links, start_seed, spec)
    result.update(robot=index, links=len(links))
    if "summary" in result:
        with open(os.path.join(work, f"{name}-{index}.json"), "w") as f:
            json.dump(result.pop("summary"), f, indent=1)
    return name, result


def percentile(values, p):
    v = sorted(values)
    return v[min(len(v) - 1, max(0, math.ceil(p / 100 * len(v)) - 1))]


def table(results):
    lines = ["| class | converged | median | 90th pct | max | max abs u | failures by cause |",
             "|---|---|---|---|---|---|---|"]
    for name in CLASSES:
        rows = [r for c, r in results if c == name]
        if not rows:
            continue
        done = [r for r in rows if r.get("converged")]
        times = [r["time"] for r in done]
        causes = {}
        for r in rows:
            if not r.get("converged"):
                key = r.get("cause", "?").split(":")[0]
                causes[key] = causes.get(key, 0) + 1
        fmt = lambda x: f"{x:.1f} s"
        lines.append("| {} | {}/{} | {} | {} | {} | {} | {} |".format(
            name, len(done), len(rows),
            fmt(statistics.median(times)) if times else "-",
            fmt(percentile(times, 90)) if times else "-",
            fmt(max(times)) if times else "-",
            f"{max(r['max_abs_u'] for r in done):.1f} N m" if done else "-",
            ", ".join(f"{k}: {v}" for k, v in sorted(causes.items())) or "-"))
    return "\n".join(lines)


def missed_target(name, results):
    """why the class misses its target, or None"""
    rows = [r for c, r in results if c == name]
    times = [r["time"] for r in rows if r.get("converged")]
    least, longest = TARGETS[name]
    if len(times) < least * len(rows):
        return f"{name}: {len(times)}/{len(rows)} converged, the target is {least:.0%}"
    if longest is not None and times and statistics.median(times) > longest:
        return f"{name}: median {statistics.median(times):.1f} s, the target is {longest:g} s"
    return None


def main():
    # the module is built for Debian's python3 (with numpy): rerun with it when this one lacks it
    try:
        import numpy  # noqa: F401
    except ImportError:
        if os.path.exists("/usr/bin/python3") and sys.executable != "/usr/bin/python3":
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        raise
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--class", dest="classes", action="append", choices=list(CLASSES))
    p.add_argument("--robots", type=int, default=12, help="robots per class")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at once")
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--json", help="also write every run's result to this file")
    p.add_argument("--keep", help="write the robots (and each run's summary) into this folder")
    p.add_argument("--check", action="store_true",
                   help="exit 1 when a class misses its target (TARGETS)")
    a = p.parse_args()
    classes = a.classes or list(CLASSES)
    if a.keep:
        os.makedirs(a.keep, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="gymsim_classes_") as temporary:
        work = a.keep or temporary
        jobs = [(a.build, name, i, links, s, work) for name in classes
                for i, links, s in robots(name, a.robots, a.seed)]
        results = []
        with concurrent.futures.ProcessPoolExecutor(a.jobs) as pool:
            for k, (name, r) in enumerate(pool.map(one, jobs), 1):
                results.append((name, r))
                print(f"robot-classes: {k}/{len(jobs)} {name} robot {r['robot']}: "
                      + ("converged at {:.1f} s".format(r["time"]) if r.get("converged")
                         else r.get("cause", "?")), file=sys.stderr)
    print(table(results))
    if a.json:
        with open(a.json, "w") as f:
            json.dump([{"class": c, **r} for c, r in results], f, indent=1)
    missed = [m for m in (missed_target(name, results) for name in classes) if m]
    for m in missed:
        print("robot-classes: " + m, file=sys.stderr)
    return 1 if a.check and missed else 0


if __name__ == "__main__":
    sys.exit(main())
