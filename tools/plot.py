#!/usr/bin/env python3
"""Figures of a gymsim run directory, in the style of the papers' figures.

    plot.py RUNDIR [--from S] [--to S] [--out DIR]

Reads RUNDIR/trajectory.csv (t, q1..qn, qd1..qdn, u.., revolutions),
RUNDIR/sections.csv (k, t, q.., qd.., u.., step_norm, active, saturated[, controller
columns]) and RUNDIR/summary.json, and writes PNGs into DIR (default
RUNDIR/figures):

    phase.png     phase portraits q_i against qd_i, q1 wrapped into [-pi, pi),
                  over the window --from..--to (paper 1, Fig. 3a/b)
    inputs.png    control inputs u_i against time over the window (Fig. 3c/d)
    period.png    angles and angular velocities over one period: the last full
                  revolution between two section crossings (Fig. 5a/b)
    poincare.png  the Poincare iterates x(k) and step_norm on a log axis
    composite.png states and torques against time, for a run whose summary
                  says controller "composite" (paper 2, Fig. 6-7)

The set is published whole: drawn into DIR.HOST.PID.HEX8.partial next to DIR,
which then replaces DIR in one step. An existing DIR, being replaced, must hold
nothing but PNG files.

Prints {"figures": [...], "skipped": {...}, "window": [from, to]} as JSON.
Bad input: one line on stderr, exit status 1 (2 if matplotlib is missing).
"""
import json
import math
import os
import re
from types import SimpleNamespace

from figure_support import Arguments, fail, figure_set, np, plt, run_main, write_png


# the columns of sections.csv that gymsim run always fills (step_norm and a controller's columns
# may be empty)
SECTION_COLUMNS = re.compile(r"k|t|q\d+|qd\d+|u\d+|active|saturated")


def read_csv(path, must_fill=lambda name: True):
    """columns by name: each cell a finite number, or empty (NaN) in a column must_fill allows"""
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    try:
        with open(path) as f:
            lines = f.read().rstrip().split("\n")  # blank lines at the end are no rows
            header, rows = lines[0].strip().split(","), [line.split(",") for line in lines[1:]]
    except UnicodeDecodeError:
        fail(f"{path}: not a text file")
    if header == [""]:
        fail(f"{path}: empty file")
    data = np.full((len(rows), len(header)), np.nan)
    for i, row in enumerate(rows):  # row i on line i + 2
        if len(row) != len(header):
            fail(f"{path}: line {i + 2} has {len(row)} cells, the header {len(header)}")
        for j, cell in enumerate(row):
            data[i, j] = number(cell, must_fill(header[j]), f"{path}: line {i + 2}, column {header[j]}")
    return {name: data[:, j] for j, name in enumerate(header)}


def number(cell, must_fill, where):
    """the cell's number (NaN when empty and allowed); a failure says `where` the cell is"""
    if not cell:
        if must_fill:
            fail(f"{where}: the cell is empty")
        return math.nan
    try:
        value = float(cell)
    except ValueError:
        fail(f"{where}: '{cell}' is not a number")
    if not math.isfinite(value):
        fail(f"{where}: '{cell}' is not a finite number")
    return value


def check_time(columns, path):
    """refuses a log whose t does not increase from row to row (row i on line i + 2)"""
    t = columns["t"]
    back = np.nonzero(np.diff(t) <= 0)[0]
    if len(back):
        i = back[0] + 1
        fail(f"{path}: line {i + 2}, column t: {t[i]} s is not after {t[i - 1]} s of line {i + 1} "
             "(time must increase)")


def read_summary(path):
    """the run's summary.json, an object"""
    if not os.path.isfile(path):
        fail(f"{path}: no such file")
    try:
        with open(path) as f:
            summary = json.load(f)
    except ValueError:  # not JSON, or not text
        fail(f"{path}: not valid JSON")
    if not isinstance(summary, dict):
        fail(f"{path}: not a JSON object")
    return summary


def finite(text):
    """a finite number, for argparse"""
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def names(columns, prefix):
    """q1, q2, ... in order (qd1.. for prefix qd; u2.. for u)"""
    found = [c for c in columns if c.startswith(prefix) and c[len(prefix):].isdigit()]
    return sorted(found, key=lambda c: int(c[len(prefix):]))


def wrap(q):
    """into [-pi, pi)"""
    return (q + math.pi) % (2 * math.pi) - math.pi


def broken(x, y):
    """NaN where the wrapped angle jumps, so lines do not cross the plot"""
    jump = np.abs(np.diff(x)) > math.pi
    x, y = x.astype(float).copy(), y.astype(float).copy()
    idx = np.nonzero(jump)[0] + 1
    return np.insert(x, idx, np.nan), np.insert(y, idx, np.nan)


def label(name):
    """q2 -> $q_2$, qd2 -> $\\dot q_2$, u2 -> $u_2$"""
    if name.startswith("qd"):
        return rf"$\dot q_{{{name[2:]}}}$"
    return rf"${name[0]}_{{{name[1:]}}}$"


def read_logs(rundir):
    """trajectory.csv and sections.csv of the run, checked"""
    path = os.path.join(rundir, "trajectory.csv")
    traj = read_csv(path)
    q, qd = names(traj, "q"), names(traj, "qd")
    if "t" not in traj or not q or len(q) != len(qd):
        fail(f"{path} lacks the columns t, q1..qn, qd1..qdn")
    if len(traj["t"]) < 2:
        fail(f"{path} has fewer than two samples")
    check_time(traj, path)
    path = os.path.join(rundir, "sections.csv")
    sections = read_csv(path, SECTION_COLUMNS.fullmatch)
    if "k" not in sections or "t" not in sections:
        fail(f"{path} lacks the columns k and t")
    check_time(sections, path)
    return traj, sections


def time_window(t, t_from, t_to):
    """--from..--to (default: the whole log) and the samples inside"""
    t_from = t[0] if t_from is None else t_from
    t_to = t[-1] if t_to is None else t_to
    if not (t_from < t_to):
        fail(f"--from {t_from} must be before --to {t_to}")
    window = (t >= t_from) & (t <= t_to)
    if window.sum() < 2:
        fail(f"the window {t_from}..{t_to} s holds fewer than two samples (run: {t[0]}..{t[-1]} s)")
    return float(t_from), float(t_to), window


def read_run(a):
    """the run's logs, its summary and the window --from..--to"""
    if not os.path.isdir(a.rundir):
        fail(f"{a.rundir}: no such run directory")
    traj, sections = read_logs(a.rundir)
    summary = read_summary(os.path.join(a.rundir, "summary.json"))
    t = traj["t"]
    t_from, t_to, window = time_window(t, a.t_from, a.t_to)
    return SimpleNamespace(
        traj=traj, sections=sections, q=names(traj, "q"), qd=names(traj, "qd"), u=names(traj, "u"), t=t,
        t_from=t_from, t_to=t_to, window=window,
        title=str(summary.get("scenario", os.path.basename(os.path.normpath(a.rundir)))),
        controller=str(summary.get("controller", "none")))


def phase(r):
    """phase portraits (paper 1, Fig. 3a/b)"""
    n = len(r.q)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4), squeeze=False)
    for i in range(n):
        ax = axes[0, i]
        x = r.traj[r.q[i]][r.window]
        y = r.traj[r.qd[i]][r.window]
        if i == 0:
            x, y = broken(wrap(x), y)
            ax.set_xlim(-math.pi, math.pi)
        ax.plot(x, y, lw=0.6)
        ax.set_xlabel(label(r.q[i]) + " [rad]")
        ax.set_ylabel(label(r.qd[i]) + " [rad/s]")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{r.title}: phase portraits, t = {r.t_from:g}..{r.t_to:g} s")
    return fig


def inputs(r):
    """control inputs (Fig. 3c/d)"""
    if not r.u:
        return "the robot has no actuators"
    fig, axes = plt.subplots(len(r.u), 1, figsize=(8, 2.2 * len(r.u) + 0.6), squeeze=False,
                             sharex=True)
    for i, name in enumerate(r.u):
        ax = axes[i, 0]
        ax.plot(r.t[r.window], r.traj[name][r.window], lw=0.7)
        ax.set_ylabel(label(name) + " [N m]")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"{r.title}: control inputs ({r.controller})")
    return fig


def period(r):
    """one period: the last revolution between two crossings (Fig. 5a/b)"""
    tk = r.sections["t"]
    if len(tk) < 2:
        return f"fewer than two section crossings ({len(tk)})"
    ta, tb = tk[-2], tk[-1]
    span = (r.t >= ta) & (r.t <= tb)
    if span.sum() < 2:
        return "the trajectory log is too sparse for the last revolution"
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name in r.q:
        # unwrapped: the log holds q1 reduced to the section level at tb
        axes[0].plot(r.t[span] - ta, np.unwrap(r.traj[name][span]), label=label(name))
    for name in r.qd:
        axes[1].plot(r.t[span] - ta, r.traj[name][span], label=label(name))
    axes[0].set_ylabel("angle [rad]")
    axes[1].set_ylabel("angular velocity [rad/s]")
    axes[1].set_xlabel(f"t - {ta:.3f} s")
    for ax in axes:
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{r.title}: one period, T = {tb - ta:.4f} s (crossings {len(tk) - 1}, {len(tk)})")
    return fig


def poincare(r):
    """the Poincare iterates (one panel per section coordinate) and step_norm"""
    sections = r.sections
    k = sections["k"]
    if len(k) < 1:
        return "no section crossings"
    # all but the section angle, constant up to rounding
    sq = [c for c in names(sections, "q")
          if np.nanmax(sections[c]) - np.nanmin(sections[c]) > 1e-9]
    sqd = names(sections, "qd")
    rows = max(len(sq), len(sqd))
    fig = plt.figure(figsize=(9, 1.7 * rows + 2.6))
    grid = fig.add_gridspec(rows + 1, 2, height_ratios=[1] * rows + [1.4])
    for col, group in enumerate((sq, sqd)):
        for row, name in enumerate(group):
            ax = fig.add_subplot(grid[row, col])
            ax.plot(k, sections[name], ".-", ms=3, lw=0.6)
            ax.set_ylabel(label(name))
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="y", useOffset=False)
    step_norm_panel(fig.add_subplot(grid[rows, :]), sections, k)
    fig.suptitle(f"{r.title}: Poincare iterates x(k), per crossing")
    return fig


def step_norm_panel(ax, sections, k):
    """step_norm per crossing on a log axis, the crossings with control active circled"""
    norm = sections.get("step_norm", np.full(len(k), np.nan))
    ok = np.isfinite(norm) & (norm > 0)
    if ok.any():
        ax.semilogy(k[ok], norm[ok], ".-", ms=3, lw=0.6)
    active = sections.get("active")
    if active is not None and ok.any() and np.nanmax(active) > 0:
        on = ok & (active > 0)
        ax.semilogy(k[on], norm[on], "o", ms=4, mfc="none", label="control active")
        ax.legend(loc="best", fontsize=8)
    ax.set_ylabel(r"$\|x(k) - x(k-1)\|$")
    ax.set_xlabel("section crossing k")
    ax.grid(alpha=0.3, which="both")


def composite(r):
    """composite control: states and torques against time (paper 2, Fig. 6-7)"""
    if r.controller != "composite":
        return None
    rows = 3 if r.u else 2
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.4 * rows + 0.6), sharex=True)
    for panel, group in enumerate((r.q, r.qd, r.u)[:rows]):
        for name in group:
            axes[panel].plot(r.t[r.window], r.traj[name][r.window], lw=0.8, label=label(name))
    axes[0].set_ylabel("angle [rad]")
    axes[1].set_ylabel("angular velocity [rad/s]")
    if r.u:
        axes[2].set_ylabel("torque [N m]")
    for ax in axes:
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{r.title}: composite control")
    return fig


# each figure's file and the function drawing it: a Figure, the reason it was skipped, or None
# when it does not apply to the run
FIGURES = [("phase.png", phase), ("inputs.png", inputs), ("period.png", period),
           ("poincare.png", poincare), ("composite.png", composite)]


def main():
    p = Arguments(description="figures of a gymsim run directory")
    p.add_argument("rundir")
    p.add_argument("--from", dest="t_from", type=finite, default=None, help="window start [s]")
    p.add_argument("--to", dest="t_to", type=finite, default=None, help="window end [s]")
    p.add_argument("--out", default=None, help="output directory (default RUNDIR/figures)")
    a = p.parse_args()
    r = read_run(a)

    out = a.out or os.path.join(a.rundir, "figures")
    written, skipped = [], {}
    with figure_set(os.path.realpath(out), [name for name, _ in FIGURES]) as folder:
        for name, draw in FIGURES:
            fig = draw(r)
            if isinstance(fig, str):
                skipped[name] = fig
            elif fig is not None:
                fig.tight_layout()
                path = os.path.join(out, name)
                write_png(fig, os.path.join(folder, name), path)
                written.append(path)
    print(json.dumps({"figures": written, "skipped": skipped, "window": [r.t_from, r.t_to]},
                     indent=2, allow_nan=False))


if __name__ == "__main__":
    run_main(main)
