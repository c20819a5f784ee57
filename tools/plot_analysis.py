#!/usr/bin/env python3
"""Figures of gymsim's analyses (matplotlib, Agg backend).

    plot_analysis.py basin SWEEP.csv -o FILE.png
        the basin of attraction of a sweep over two varied quantities (paper 2,
        Fig. 8; a law's capture region around the orbit): each grid point coloured
        by its time to converge, grey where it did not, black where singular.
        A sweep over one quantity gives a strip.
    plot_analysis.py lyapunov HISTORY.csv -o FILE.png
        the convergence history of a Lyapunov spectrum (per second) against the
        simulated time accumulated.

Bad input: one line on stderr, exit status 1 (2 if matplotlib is missing).
"""
import csv

from figure_support import Arguments, fail, np, plt, run_main, save_png


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if not rows:
        fail(f"{path} has no rows")
    return rows


QUIET = False


def save(fig, out):
    save_png(fig, out)
    if not QUIET:
        print(f'{{"figure": "{out}"}}')


def basin(path, out):
    rows = read(path)
    fixed = {"index", "status", "converged", "time_to_converge", "max_abs_u", "singular", "message"}
    axes = [c for c in rows[0].keys() if c not in fixed]
    if not 1 <= len(axes) <= 2:
        fail(f"a basin plot needs one or two varied quantities, {path} has {len(axes)}")
    x = np.array([float(r[axes[0]]) for r in rows])
    y = np.array([float(r[axes[1]]) for r in rows]) if len(axes) == 2 else np.zeros(len(rows))
    conv = np.array([r["converged"] == "1" for r in rows])
    sing = np.array([r["singular"] == "1" for r in rows])
    t = np.array([float(r["time_to_converge"]) if r["time_to_converge"] else np.nan for r in rows])
    fig, ax = plt.subplots(figsize=(7, 5.5 if len(axes) == 2 else 2.5))
    size = max(8, 4000 / max(1, len(rows)))
    if (~conv & ~sing).any():
        ax.scatter(x[~conv & ~sing], y[~conv & ~sing], s=size, marker="s", c="0.8", label="did not converge")
    if sing.any():
        ax.scatter(x[sing], y[sing], s=size, marker="s", c="k", label="singular")
    timed = conv & np.isfinite(t)
    if (conv & ~timed).any():  # converged, no time reported
        ax.scatter(x[conv & ~timed], y[conv & ~timed], s=size, marker="s", c="tab:green", label="converged")
    if timed.any():
        sc = ax.scatter(x[timed], y[timed], s=size, marker="s", c=t[timed], cmap="viridis", label="converged")
        fig.colorbar(sc, ax=ax, label="time to converge [s]")
    ax.set_xlabel(axes[0])
    if len(axes) == 2:
        ax.set_ylabel(axes[1])
    else:
        ax.set_yticks([])
    ax.set_title(f"basin of attraction: {conv.sum()} of {len(rows)} runs converge")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=8, frameon=False)
    fig.tight_layout()
    save(fig, out)


def lyapunov(path, out):
    rows = read(path)
    names = [c for c in rows[0].keys() if c != "t"]
    t = np.array([float(r["t"]) for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for n in names:
        ax.plot(t, [float(r[n]) for r in rows], lw=1, label=n.replace("lambda", "λ"))
    ax.axhline(0, color="k", lw=0.5)
    # the estimates settle like 1/T: a log time axis, and limits from the later half
    ax.set_xscale("log")
    late = [abs(float(r[n])) for r in rows[len(rows) // 2 :] for n in names]
    if late and max(late) > 0:
        ax.set_ylim(-3 * max(late), 3 * max(late))
    ax.set_xlabel("simulated time accumulated [s] (log)")
    ax.set_ylabel("exponent estimate [1/s]")
    ax.set_title("Lyapunov spectrum (QR method), per second")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, out)


def main():
    p = Arguments(description="figures of gymsim's analyses")
    p.add_argument("kind", choices=["basin", "lyapunov"])
    p.add_argument("csv")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    a = p.parse_args()
    global QUIET
    QUIET = a.quiet
    (basin if a.kind == "basin" else lyapunov)(a.csv, a.output)


if __name__ == "__main__":
    run_main(main)
