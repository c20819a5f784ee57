#!/usr/bin/env python3
"""Soak test: hundreds of randomised short gymsim jobs, valid and invalid, run in parallel, with
two writers on one output, kill -9 and SIGINT, SIGTERM or SIGHUP at random moments, checking
gymsim's promises:

- no crash: every job exits 0, 1, 2 or 3, never by a signal it did not get;
- a failed job (exit 1 or 2) says why in exactly one stderr line beginning "gymsim: ";
- a job refused or failed (exit 1 or 2) leaves no output behind (one that diverged, exit 3,
  publishes its files, saying so);
- a job interrupted by SIGINT, SIGTERM or SIGHUP exits 128 + the signal with one last stderr
  line "gymsim: interrupted by ...", and leaves no temporary and, for a name of its own, no
  output;
- one name for two outputs of a job is refused;
- a job that succeeds leaves a whole output: every CSV row as long as its header, JSON that
  parses, no NaN or infinity in any output;
- when everything has ended, no temporary (*.partial) is left, but those of killed writers;
  and the next writer of such a name removes them.

Usage: scripts/soak.py [--cases N] [--jobs J] [--seed S] [--gymsim PATH] [--keep DIR]
Prints one line per finding and a summary line; exits 1 if anything broke a promise.
"""
import argparse
import concurrent.futures
import csv
import io
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["free-grm1-case1", "free-grm1-perturbed", "ddfc-grm1-case1", "composite-acrobot",
             "composite-chain4-hip"]
MODELS = ["gymnast-grm1.xml", "gymnast-grm2.xml", "acrobot.xml"]
# values a careless user types, for parameters that take numbers
BAD_NUMBERS = ["nan", "inf", "-inf", "1e308", "-1e308", "-1", "0", "", "abc", "1,2", "1e-300"]
STATE = "--state=-3.14159265358979,0,0,7.483,-0.278,4.383"


def scenario(name):
    return os.path.join(ROOT, "models", "scenarios", name + ".xml")


def model(name):
    return os.path.join(ROOT, "models", name)


def maybe_bad(rng, good):
    """GOOD most of the time, else a bad value."""
    return good if rng.random() < 0.7 else rng.choice(BAD_NUMBERS)


def random_set(rng):
    name, good = rng.choice([
        ("initial.qvel.0", f"{rng.uniform(6.5, 8.5):.3f}"), ("run.log_dt", "0.01"),
        ("section.level", rng.choice(["-3.14159", "3.14159", "9.42477", "0"])),
        ("ddfc.u_max", "300"), ("ddfc.epsilon", "1"), ("composite.singular_tol",
                                                       rng.choice(["0", "0.01"])),
        ("composite.on_singular", rng.choice(["stop", "saturate"])), ("nosuch.param", "1"),
        ("initial.qpos", "0,0"), ("run.duration", "1")])
    return ["--set", f"{name}={maybe_bad(rng, good)}"]


def job(rng, out):
    """One random command line writing OUT (a file or a directory): (argv, output kind)."""
    kind = rng.choice(["run", "run", "sweep", "render", "stick", "lyapunov", "linearize",
                       "shoot", "genmodel", "plot", "same-name"])
    sc = scenario(rng.choice(SCENARIOS))
    duration = maybe_bad(rng, f"{rng.uniform(0.2, 3):.2f}")
    sets = random_set(rng) if rng.random() < 0.5 else []
    if kind == "run":
        return ["run", sc, "--duration", duration, "--out", out] + sets, "dir"
    if kind == "sweep":
        vary = rng.choice(["initial.qvel.0=7:8:3", "initial.qvel.1=-1:1:2", "run.duration=1:-1:2",
                           "nosuch=0:1:2", "initial.qvel.0=7:8:0"])
        extra = ["--samples", maybe_bad(rng, "3")] if rng.random() < 0.3 else []
        return ["sweep", sc, "--duration", duration, "--threads", maybe_bad(rng, "1"), "--vary",
                vary, "-o", out + ".csv"] + extra + sets, "csv"
    if kind == "render":
        size = rng.choice(["160x120", "320x240", "321x240", "0x0", "99999x99999"])
        return ["render", sc, "--duration", duration, "--size", size, "--fps",
                maybe_bad(rng, "30"), "-o", out + ".mp4"] + sets, "file"
    if kind == "stick":
        return ["stick", sc, "--duration", duration, "--size", "320x240", "--instants",
                maybe_bad(rng, "8"), "-o", out + ".png"] + sets, "file"
    if kind == "lyapunov":
        return ["lyapunov", model("gymnast-grm1.xml"), STATE, "--duration", duration,
                "--history", out + ".csv"], "csv"
    if kind == "linearize":
        return ["linearize", model("gymnast-grm1.xml"), STATE, "--tau",
                maybe_bad(rng, "0.005"), "--threads", maybe_bad(rng, "1")], None
    if kind == "shoot":
        return ["shoot", model("gymnast-grm1.xml"), "--qd1", maybe_bad(rng, "7.483"),
                "--guess", "-0.278,4.383"], None
    if kind == "genmodel":
        links = ";".join(f"{maybe_bad(rng, '1')},{rng.uniform(0.01, 0.5):.3f},1,0.5"
                         for _ in range(rng.randint(1, 4)))
        return ["genmodel", "--links", links, "--name", rng.choice(["ok", 'a"b<c>&d']),
                "--source", rng.choice(["paper", "x --> <y/>"]), "-o", out + ".xml"], "xml"
    if kind == "same-name":
        # two outputs of one job under one name: refused before any work
        return rng.choice([
            ["render", sc, "--duration", "0.2", "--size", "160x120", "-o", out + ".mp4",
             "--snapshot", out + ".mp4"],
            ["sweep", sc, "--duration", "0.1", "--vary", "initial.qvel.0=7:8:2", "-o",
             out + ".csv", "--png", out + ".csv"],
            ["lyapunov", model("gymnast-grm1.xml"), STATE, "--duration", "0.5", "--history",
             out + ".csv", "--png", out + ".csv"]]), "refused"
    return ["plot", out, "--to", maybe_bad(rng, "2")], None


def snapshot(path):
    """Bytes of every file under PATH (a file or a directory), or None if it does not exist."""
    if os.path.isfile(path):
        with open(path, "rb") as f:
            return {"": f.read()}
    if not os.path.isdir(path):
        return None
    files = {}
    for folder, _, names in os.walk(path):
        for name in names:
            p = os.path.join(folder, name)
            with open(p, "rb") as f:
                files[os.path.relpath(p, path)] = f.read()
    return files


NON_FINITE = {"nan", "-nan", "inf", "-inf", "infinity", "-infinity"}


def refuse_constant(name):
    raise ValueError(name)


def problem_in(name, data):
    """What is wrong with the output file NAME holding DATA, or None."""
    text = data.decode("utf-8", "replace")
    if name.endswith(".json"):
        try:
            json.loads(text, parse_constant=refuse_constant)
        except ValueError:
            return f"{name} is not JSON of finite numbers"
    elif name.endswith(".csv"):
        rows = list(csv.reader(io.StringIO(text)))
        if not rows or any(len(r) != len(rows[0]) for r in rows):
            return f"{name} has a row of the wrong length"
        if any(c.strip().lower() in NON_FINITE for r in rows for c in r):
            return f"{name} holds a non-finite number"
    elif name.endswith(".xml"):
        try:
            xml.etree.ElementTree.fromstring(text)
        except xml.etree.ElementTree.ParseError as e:
            return f"{name} is not XML ({e})"
    return None


def whole(path):
    """None if the output at PATH is whole, else what is wrong with it."""
    for rel, data in (snapshot(path) or {}).items():
        name = os.path.join(path, rel) if rel else path
        if name.endswith(".partial"):
            return f"{name} is a temporary"
        problem = problem_in(name, data)
        if problem:
            return problem
    return None


class Soak:
    def __init__(self, args):
        self.args = args
        self.work = args.keep or tempfile.mkdtemp(prefix="gymsim_soak_")
        os.makedirs(self.work, exist_ok=True)
        self.lock = threading.Lock()
        self.findings, self.counts, self.killed = [], {}, []

    def found(self, text):
        with self.lock:
            self.findings.append(text)
            print("soak: " + text, flush=True)

    def count(self, key):
        with self.lock:
            self.counts[key] = self.counts.get(key, 0) + 1

    def one(self, i):
        rng = random.Random(self.args.seed * 100003 + i)
        # half the jobs share eight names, so that writers collide; the others have their own,
        # which must not exist after a failure
        shared = rng.random() < 0.5
        out = os.path.join(self.work, f"out{rng.randrange(8)}" if shared else f"own{i}")
        argv, kind = job(rng, out)
        target = argv[argv.index("-o") + 1] if "-o" in argv else (
            argv[argv.index("--out") + 1] if "--out" in argv else
            argv[argv.index("--history") + 1] if "--history" in argv else None)
        kill_after = rng.uniform(0.05, 1.5) if rng.random() < 0.2 else None
        # half the kills are kill -9, the others a signal gymsim catches
        sent = rng.choice([signal.SIGKILL, signal.SIGKILL, signal.SIGKILL, signal.SIGINT,
                           signal.SIGTERM, signal.SIGHUP])
        proc = subprocess.Popen([self.args.gymsim] + argv, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, cwd=self.work)
        try:
            out_text, err_text = proc.communicate(timeout=kill_after or 300)
            sent = None
        except subprocess.TimeoutExpired:
            sent = sent if kill_after else signal.SIGKILL
            proc.send_signal(sent)
            out_text, err_text = proc.communicate()
        code = proc.returncode
        self.count(argv[0])
        err = err_text.decode("utf-8", "replace")
        own = target if not shared else None
        if sent in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP) and code == 128 + sent:
            self.count("interrupted")
            lines = err.splitlines()
            if not lines or not lines[-1].startswith("gymsim: interrupted by "):
                self.found(f"exit {code} after signal {sent} without the line: {' '.join(argv)}")
            if own and os.path.exists(own):
                self.found(f"interrupted by signal {sent}, left {own}: {' '.join(argv)}")
            return
        if sent in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP) and code == -sent:
            self.count("interrupted before main")  # the handler is not yet in place
            return
        if kind == "refused" and code != 1:
            self.found(f"two outputs under one name not refused (exit {code}): {' '.join(argv)}")
        self.check(argv, code, err, own, target, sent == signal.SIGKILL)

    def check(self, argv, code, err, own, target, killed):
        line = " ".join(argv)
        if code in (1, 2) and own and os.path.exists(own):
            self.found(f"exit {code} left {own}: {line}")
        if code == -signal.SIGKILL and killed:
            self.count("killed")
            with self.lock:
                self.killed.append((argv[0], target))
            return
        if code < 0 or code not in (0, 1, 2, 3):
            self.found(f"exit {code} (signal?) from: {line}")
            return
        self.count(f"exit {code}")
        if code in (1, 2):
            lines = err.splitlines()
            if not lines or not lines[-1].startswith("gymsim: ") or \
                    sum(l.startswith("gymsim: ") for l in lines) != 1:
                self.found(f"exit {code} without one error line ({len(lines)} lines): {line}")
        if target and code == 0:
            problem = whole(target)
            if problem:
                self.found(f"{problem} after: {line}")

    def clean_up_after_the_killed(self):
        """a valid job of the same kind on each killed writer's name: it must remove the
        temporary the killed one left"""
        free = scenario("free-grm1-case1")
        good = {"run": ["run", free, "--duration", "0.2", "--out"],
                "render": ["render", free, "--duration", "0.1", "--size", "160x120", "-o"],
                "stick": ["stick", free, "--duration", "3", "--size", "160x120", "-o"],
                "sweep": ["sweep", free, "--duration", "0.1", "--vary", "initial.qvel.0=7:8:2",
                          "-o"],
                "lyapunov": ["lyapunov", model("gymnast-grm1.xml"), STATE, "--duration", "0.5",
                             "--history"],
                "genmodel": ["genmodel", "--links", "1,0.1,1,0.5;1,0.1,1,0.5", "-o"]}
        for kind, target in self.killed:
            if kind in good and target:
                r = subprocess.run([self.args.gymsim] + good[kind] + [target], cwd=self.work,
                                   capture_output=True)
                if r.returncode != 0:
                    self.found(f"the clean-up {kind} into {target} failed: {r.stderr!r}")

    def run(self):
        start = time.time()
        with concurrent.futures.ThreadPoolExecutor(self.args.jobs) as pool:
            for f in concurrent.futures.as_completed(
                    [pool.submit(self.one, i) for i in range(self.args.cases)]):
                f.result()
        self.clean_up_after_the_killed()
        for folder, dirs, names in os.walk(self.work):
            for name in dirs + names:
                if name.endswith(".partial"):
                    self.found(f"temporary left behind: {os.path.join(folder, name)}")
        for entry in os.listdir(self.work):
            problem = whole(os.path.join(self.work, entry))
            if problem:
                self.found(f"at the end: {problem}")
        counts = ", ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))
        print(f"soak: {self.args.cases} cases in {time.time() - start:.0f} s ({counts}); "
              f"{len(self.findings)} findings", flush=True)
        if not self.args.keep:
            shutil.rmtree(self.work, ignore_errors=True)
        return 1 if self.findings else 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cases", type=int, default=300)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--gymsim", default=os.path.join(ROOT, "build", "tools", "gymsim"))
    p.add_argument("--keep", help="work in this directory and keep it")
    return Soak(p.parse_args()).run()


if __name__ == "__main__":
    sys.exit(main())
