"""The Python module against the command line and against the closed loops it promises.

Run by ctest (Python.Module) with PYTHONPATH=build/python and GYMSIM=build/tools/gymsim.
"""
import csv
import ctypes
import json
import math
import os
import re
import signal
import statistics
import subprocess
import threading
import time

import numpy as np
import pytest

import gymsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GYMSIM = os.environ.get("GYMSIM", os.path.join(ROOT, "build", "tools", "gymsim"))
FREE = os.path.join(ROOT, "models", "scenarios", "free-grm1-case1.xml")
DDFC = os.path.join(ROOT, "models", "scenarios", "ddfc-grm1-case1.xml")
ACROBOT = os.path.join(ROOT, "models", "scenarios", "composite-acrobot.xml")
GRM1 = os.path.join(ROOT, "models", "gymnast-grm1.xml")
CHAIN4 = os.path.join(ROOT, "models", "chain4.xml")


def cli(*args):
    """gymsim's stdout as JSON (the command must succeed)."""
    out = subprocess.run([GYMSIM, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def read_csv(path):
    """{column: numpy array} of a CSV written by gymsim (empty cells as NaN)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        try:
            columns[name] = np.array([float(c) if c != "" else math.nan for c in cells])
        except ValueError:
            columns[name] = np.array(cells, dtype=object)
    return columns


def stack(columns, names):
    return np.column_stack([columns[n] for n in names])


def same(a, b):
    """bit for bit, NaN equal to NaN"""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind not in "fc":
        a = a.astype(float)
    if b.dtype.kind not in "fc":
        b = b.astype(float)
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


def without_wall(summary):
    """a summary without the keys that time the machine"""
    s = {k: v for k, v in summary.items() if k not in ("wall_seconds", "ms_per_frame")}
    if "controller_summary" in s:
        s["controller_summary"] = {k: v for k, v in s["controller_summary"].items()
                                   if k != "design_seconds"}
    return s


# --- the command line's results, bit for bit ------------------------------------------------


def test_run_equals_the_command_line(tmp_path):
    out = str(tmp_path / "run")
    summary = cli("run", DDFC, "--duration", "12", "--set", "ddfc.u_max=300", "--out", out)
    r = gymsim.run(DDFC, duration=12, set={"ddfc.u_max": 300})
    assert without_wall(r.summary) == without_wall(summary)
    n = 3
    traj = read_csv(os.path.join(out, "trajectory.csv"))
    assert same(r.trajectory["t"], traj["t"])
    assert same(r.trajectory["qpos"], stack(traj, [f"q{i}" for i in range(1, n + 1)]))
    assert same(r.trajectory["qvel"], stack(traj, [f"qd{i}" for i in range(1, n + 1)]))
    assert same(r.trajectory["u"], stack(traj, ["u2", "u3"]))
    assert same(r.trajectory["revolutions"], traj["revolutions"])
    sec = read_csv(os.path.join(out, "sections.csv"))
    for key in ("k", "t", "step_norm", "active", "saturated", "y1", "difference"):
        assert same(r.sections[key], sec[key]), key
    assert same(r.sections["qvel"], stack(sec, ["qd1", "qd2", "qd3"]))
    assert same(r.sections["u"], stack(sec, ["u2", "u3"]))
    assert r.sections["active"].any()


def test_summary_controller_and_trajectory_shapes():
    r = gymsim.run(FREE, duration=1)
    assert r.summary["status"] == "ok" and r.summary["controller"] == "none"
    n = len(r.trajectory["t"])
    assert r.trajectory["qpos"].shape == (n, 3) and r.trajectory["u"].shape == (n, 2)
    assert r.trajectory["revolutions"].dtype.kind == "i"
    assert r.sections["qpos"].shape == (len(r.sections["k"]), 3)


def test_sweep_equals_the_command_line(tmp_path):
    out = str(tmp_path / "s.csv")
    cli("sweep", DDFC, "--vary", "initial.qvel.1=-0.5:0.5:3", "--duration", "8", "--threads", "2",
        "-o", out)
    s = gymsim.sweep(DDFC, vary={"initial.qvel.1": (-0.5, 0.5, 3)}, duration=8, threads=2)
    c = read_csv(out)
    for key in ("index", "initial.qvel.1", "time_to_converge", "max_abs_u"):
        assert same(s[key], c[key]), key
    assert list(s["status"]) == list(c["status"])
    assert same(s["converged"], c["converged"]) and same(s["singular"], c["singular"])


def test_random_sweep_equals_the_command_line(tmp_path):
    # DDFC, so that the rows' results differ from each other (free motion's are all NaN and 0)
    out = str(tmp_path / "s.csv")
    cli("sweep", DDFC, "--samples", "4", "--seed", "3", "--vary", "initial.qvel.1=-1:1",
        "--vary", "initial.qvel.2=2:3", "--duration", "6", "--threads", "2", "-o", out)
    s = gymsim.sweep(DDFC, vary={"initial.qvel.1": (-1, 1), "initial.qvel.2": (2, 3)}, samples=4,
                     seed=3, duration=6, threads=2)
    c = read_csv(out)
    for key in ("index", "initial.qvel.1", "initial.qvel.2", "time_to_converge", "max_abs_u"):
        assert same(s[key], c[key]), key
    assert list(s["status"]) == list(c["status"])
    assert same(s["converged"], c["converged"]) and same(s["singular"], c["singular"])
    assert len(set(s["max_abs_u"])) == 4  # four different runs, compared result by result


def test_shoot_linearize_lyapunov_equal_the_command_line():
    o = gymsim.shoot(GRM1, qd1=7.483)
    c = cli("shoot", GRM1, "--qd1", "7.483")
    assert same(o["x0"], c["x0"]) and o["period"] == c["period"] and o["residual"] == c["residual"]
    state = ",".join(repr(v) for v in o["x0"])
    lin = gymsim.linearize(GRM1, o["x0"], tau=0.005, threads=1)
    c = cli("linearize", GRM1, "--state=" + state, "--threads", "2")
    assert same(lin["A"], c["A"]) and same(lin["B"], c["B"])
    assert same(lin["eigenvalues"], [complex(re, im) for re, im in c["eigenvalues"]])
    assert lin["coordinates"] == c["coordinates"]
    ly = gymsim.lyapunov(GRM1, o["x0"], duration=2)
    c = cli("lyapunov", GRM1, "--state=" + state, "--duration", "2")
    assert same(ly["spectrum"], c["spectrum"]) and ly["status"] == c["status"]
    assert ly["history"].shape == (2, 6)


def test_genmodel_writes_the_command_lines_file(tmp_path):
    links = [(1.0, 0.083, 1.0, 0.5), (1.0, 0.083, 1.0, 0.5)]
    mine, theirs = str(tmp_path / "py.xml"), str(tmp_path / "cli.xml")
    text = gymsim.genmodel(links, convention="chain", path=mine, name="two")
    subprocess.run([GYMSIM, "genmodel", "--links", "1,0.083,1,0.5;1,0.083,1,0.5", "--convention",
                    "chain", "--name", "two", "-o", theirs], check=True, capture_output=True)
    assert open(mine).read() == open(theirs).read() == text
    assert gymsim.run(mine, duration=0.5).summary["status"] == "ok"


def test_render_and_stick_equal_the_command_line(tmp_path):
    v, w = str(tmp_path / "py.mp4"), str(tmp_path / "cli.mp4")
    j = gymsim.render(FREE, v, duration=0.5, fps=30, size=(320, 240))
    c = cli("render", FREE, "-o", w, "--duration", "0.5", "--fps", "30", "--size", "320x240")
    assert without_wall(j) == without_wall({**c, "video": v, "bytes": j["bytes"]})
    assert j["frames"] == 15 and os.path.getsize(v) == j["bytes"]
    # side by side: the right run's summary is the command line's too
    j2 = gymsim.render(FREE, v, duration=0.5, fps=30, size=(320, 240),
                       compare_set={"initial.qvel.1": 1})
    c2 = cli("render", FREE, "-o", w, "--duration", "0.5", "--fps", "30", "--size", "320x240",
             "--compare-set", "initial.qvel.1=1")
    assert without_wall(j2["compare"]) == without_wall(c2["compare"])
    assert j2["compare"]["final_state"] != j2["final_state"]
    # the stick style too
    j = gymsim.render(FREE, v, duration=0.5, fps=30, size=(320, 240), style="stick",
                      stick_instants=4)
    c = cli("render", FREE, "-o", w, "--duration", "0.5", "--fps", "30", "--size", "320x240",
            "--style", "stick", "--stick-instants", "4")
    assert without_wall(j) == without_wall({**c, "video": v, "bytes": j["bytes"]})
    assert j["style"] == "stick" and j["stick_instants"] == 4 and j["frames"] == 15
    p = str(tmp_path / "s.png")
    s = gymsim.stick(FREE, p, duration=3, instants=8, size=(320, 240))
    assert s["instants"] == 8 and os.path.getsize(p) > 0
    # a law written in Python drives the pictures too: zeros draw the free motion's revolution
    z = gymsim.stick(FREE, p, duration=3, instants=8, size=(320, 240),
                     controller=lambda t, q, qd: np.zeros(2))
    assert z["controller"] == "python" and z["revolution"] == s["revolution"]


# --- laws written in Python ------------------------------------------------------------------


def test_a_law_of_zeros_is_free_motion_exactly():
    free = gymsim.run(FREE, duration=3)
    zero = gymsim.run(FREE, duration=3, controller=lambda t, q, qd: np.zeros(2))
    for key in ("t", "qpos", "qvel", "u", "revolutions"):
        assert same(zero.trajectory[key], free.trajectory[key]), key
    assert zero.summary["controller"] == "python"
    assert zero.summary["final_state"] == free.summary["final_state"]


def test_a_section_law_without_pulses_is_free_motion_exactly():
    class Silent:
        def section(self, k, t, qpos, qvel):
            return None

    free = gymsim.run(FREE, duration=3)
    quiet = gymsim.run(FREE, duration=3, controller=Silent())
    assert same(quiet.trajectory["qpos"], free.trajectory["qpos"])
    assert not quiet.sections["active"].any()


def test_the_logged_torques_are_the_laws():
    answers = {}

    def law(t, qpos, qvel):
        u = np.array([5 * math.sin(3 * t), -2 * math.cos(t)])
        answers[t] = u
        return u

    r = gymsim.run(FREE, duration=1, set={"run.log_dt": 0}, controller=law)
    t, u = r.trajectory["t"], r.trajectory["u"]
    times = sorted(answers)
    assert len(t) == len(times) + 1  # a sample at 0 and one after every step
    # the sample at a step's end holds the torques the law answered at its start
    for i in range(1, len(t)):
        assert same(u[i], answers[times[i - 1]])
        assert times[i - 1] < t[i]
    assert r.summary["steps"] == len(times)


def test_a_section_law_pulse_is_held_and_logged():
    class Kick:
        def __init__(self):
            self.calls = []

        def section(self, k, t, qpos, qvel):
            self.calls.append((k, t, qpos.copy(), qvel.copy()))
            return (np.array([10.0, -10.0]), 0.02) if k % 2 else None

    law = Kick()
    r = gymsim.run(FREE, duration=5, controller=law)
    s = r.sections
    assert len(law.calls) == len(s["k"]) > 4
    assert same(s["t"], [c[1] for c in law.calls])
    assert same(s["qvel"], [c[3] for c in law.calls])
    assert same(s["active"], [k % 2 == 1 for k in s["k"]])
    assert same(s["u"][0], [10.0, -10.0]) and same(s["u"][1], [0.0, 0.0])
    # held for 20 ms from the crossing, then zero
    t, u = r.trajectory["t"], r.trajectory["u"]
    t1 = s["t"][0]
    inside = (t > t1 + 1e-9) & (t <= t1 + 0.02 - 1e-9)
    after = (t > t1 + 0.02 + 1e-9) & (t < s["t"][1])
    assert inside.any() and (u[inside] == [10.0, -10.0]).all() and (u[after] == 0).all()


def test_joint_pd_in_python_equals_joint_pd_in_cpp():
    def pd(t, qpos, qvel):
        return -40.0 * (qpos[1:] - 0.0) - 4.0 * qvel[1:]

    py = gymsim.run(FREE, duration=2, controller=pd)
    cc = gymsim.run(FREE, duration=2,
                    set={"controller": "joint_pd", "joint_pd.kp": 40.0, "joint_pd.kd": 4.0})
    assert np.allclose(py.trajectory["qpos"], cc.trajectory["qpos"], rtol=0, atol=1e-12)


# --- errors ----------------------------------------------------------------------------------


def test_errors_are_python_exceptions_with_the_command_lines_lines(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such file"):
        gymsim.run("no/such/scenario.xml")
    with pytest.raises(ValueError, match="run.duration"):
        gymsim.run(FREE, set={"run.duration": -1})
    with pytest.raises(ValueError, match="parameter no.such.thing is unknown"):
        gymsim.run(FREE, set={"no.such.thing": 1})
    with pytest.raises(ValueError, match="fps must be in"):
        gymsim.render(FREE, str(tmp_path / "never.mp4"), fps=0)
    with pytest.raises(ValueError, match="plots 'steps': expected"):
        gymsim.render(FREE, str(tmp_path / "never.mp4"), plots="steps")
    with pytest.raises(ValueError, match="plots 'distance' is not a plot of this run"):
        gymsim.render(FREE, str(tmp_path / "never.mp4"), duration=0.5, plots="distance")
    with pytest.raises(ValueError, match="style 'cartoon': must be video or stick"):
        gymsim.render(FREE, str(tmp_path / "never.mp4"), style="cartoon")
    with pytest.raises(ValueError):
        gymsim.shoot(GRM1, qd1=7.483, guess=[1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="tau"):
        gymsim.linearize(GRM1, [-math.pi, 0, 0, 7.483, 0, 4], tau=-1)
    with pytest.raises(ValueError, match="4 numbers"):
        gymsim.genmodel([(1, 0, 1)])
    with pytest.raises(TypeError):
        gymsim.run(FREE, controller=42)
    with pytest.raises(ValueError, match="command line|mpirun|vary|samples"):
        gymsim.sweep(FREE, vary={"initial.qvel.1": (0, 1)})


def test_a_bad_answer_names_the_step_and_time():
    with pytest.raises(ValueError, match=r"step 0 \(t = 0 s\).*3 values.*2 joint torques"):
        gymsim.run(FREE, duration=1, controller=lambda t, q, qd: np.zeros(3))

    def late_nan(t, q, qd):
        return np.array([0.0, math.nan]) if t > 0.0105 else np.zeros(2)

    with pytest.raises(ValueError, match=r"step 11 \(t = 0.011 s\) is not finite"):
        gymsim.run(FREE, duration=1, controller=late_nan)

    class BadPulse:
        def section(self, k, t, q, qd):
            return (np.zeros(2), -1.0)

    with pytest.raises(ValueError, match="section crossing 1"):
        gymsim.run(FREE, duration=3, controller=BadPulse())


def test_the_laws_exception_comes_back_as_itself():
    class Mine(Exception):
        pass

    def law(t, q, qd):
        if t > 0.5:
            raise Mine("from the law")
        return np.zeros(2)

    with pytest.raises(Mine, match="from the law"):
        gymsim.run(FREE, duration=2, controller=law)


def test_a_diverged_run_is_gymsim_diverged_with_its_result():
    with pytest.raises(gymsim.Diverged) as e:
        gymsim.run(FREE, duration=5, controller=lambda t, q, qd: np.full(2, 1e12))
    assert isinstance(e.value, gymsim.RunError)
    assert e.value.result.summary["status"] == "diverged"
    assert len(e.value.result.trajectory["t"]) > 0


def test_a_diverging_lyapunov_start_is_gymsim_diverged_and_a_huge_one_is_refused():
    with pytest.raises(gymsim.Diverged) as e:
        gymsim.lyapunov(GRM1, state=[0, 0, 0, 1e9, 1e9, 1e9], duration=1)
    assert e.value.result["status"] == "diverged"
    with pytest.raises(ValueError, match=r"state component 0 = 1e\+300 is outside"):
        gymsim.lyapunov(GRM1, state=[1e300] * 6, duration=1)


# --- threads, interrupts, memory ------------------------------------------------------------


def test_the_gil_is_released_while_cpp_runs():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    worker = threading.Thread(target=count)
    worker.start()
    start = time.perf_counter()
    gymsim.run(FREE, duration=60)
    elapsed = time.perf_counter() - start
    stop.set()
    worker.join()
    during = [t for t in ticks if start <= t <= start + elapsed]
    # a thread that could not take the GIL would not tick at all while the run went on
    assert elapsed > 0.2 and len(during) > 0.2 * elapsed / 0.001 * 0.2


# Ctrl-C reaches C++ work at once: the work polls it before every simulated step (runs,
# shootings, linearizations, designs and their trials) and a thread that waits for others polls
# it every 5 ms. What the test bounds is the work done after the signal, the process's CPU time
# from the signal to the KeyboardInterrupt (all threads), not the wall time, which a loaded
# machine stretches. Measured on 2 cores with both busy with other tests (5 tries of each job
# below): 0.2-17.6 ms of CPU (4-40 ms of wall); a job that polled only when its design, trial
# or grid search ended would spend 1-15 s of CPU. The bound is 5x the largest measured. CPU time
# does not grow while a thread sleeps, so a wait that polled too seldom would not show in it:
# the wall time from the signal is bounded too, loosely (3 s: a loaded machine's scheduling, far
# below the seconds such a wait or a poll at the end of a design would take).
INTERRUPT_CPU = 0.1  # [s]
INTERRUPT_WALL = 3.0  # [s]


def interrupted_within(cpu_seconds, job):
    """SIGINT 0.3 s into job(): KeyboardInterrupt, after at most `cpu_seconds` of CPU"""
    sent = []

    def interrupt():
        sent.append((time.process_time(), time.perf_counter()))
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        job()  # seconds of work at least: only the interrupt ends it this soon
    spent = time.process_time() - sent[0][0]
    late = time.perf_counter() - sent[0][1]
    timer.join()
    assert spent < cpu_seconds
    assert late < INTERRUPT_WALL


def test_keyboard_interrupt_stops_a_long_run():
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.run(FREE, duration=1e6))
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.run(
        FREE, duration=1e6, controller=lambda t, q, qd: np.zeros(2)))
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.run(DDFC, duration=1e6))


def test_keyboard_interrupt_stops_a_sweep_on_threads():
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.sweep(
        FREE, vary={"initial.qvel.1": (-1, 1, 4)}, duration=1e5, threads=2))


def test_keyboard_interrupt_stops_designs_and_shooting():
    """the automatic DDFC design (15 s of trials on two threads), a sweep whose runs each make
    one, and a grid search for a 4-link orbit (2.8 s) are interrupted while they work"""
    auto = {"ddfc.design": "auto"}
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.run(DDFC, set=auto))
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.sweep(
        DDFC, vary={"initial.qvel.1": (-1, 1, 2)}, set=auto, threads=2))
    interrupted_within(INTERRUPT_CPU, lambda: gymsim.shoot(CHAIN4, 7.5))


class MallInfo2(ctypes.Structure):
    """glibc's struct mallinfo2: what malloc holds, over all its arenas [bytes]"""
    _fields_ = [(name, ctypes.c_size_t) for name in (
        "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks",
        "fordblks", "keepcost")]


def malloc_in_use_kib():
    """the heap blocks allocated and not freed (mmapped ones included) [KiB]"""
    libc = ctypes.CDLL(None)
    libc.mallinfo2.restype = MallInfo2
    info = libc.mallinfo2()
    return (info.uordblks + info.hblkhd) // 1024


def test_no_leak_over_a_thousand_short_runs():
    law = lambda t, q, qd: np.zeros(2)  # noqa: E731
    in_use = []
    for _ in range(1200):
        gymsim.run(FREE, duration=0.02, controller=law)
        in_use.append(malloc_in_use_kib())
    # what malloc has handed out and not taken back, not the resident set (which swings by a
    # whole 10 MB mjData as glibc keeps or returns freed blocks): measured, the median of runs
    # 1000-1200 is 6 KiB above that of runs 200-400, within a 34 KiB swing; keeping each run's
    # result alive (2 KiB of arrays) raises it by 1.6 MiB, a model per run (~50 KiB) by 40 MB
    grown = statistics.median(in_use[1000:]) - statistics.median(in_use[200:400])
    assert grown < 512, f"malloc's blocks in use grew by {grown} KiB over 800 runs"


# --- help ------------------------------------------------------------------------------------


def option_texts(command):
    """the description of every option of `gymsim COMMAND --help`, by option"""
    out = subprocess.run([GYMSIM, command, "--help"], capture_output=True, text=True).stdout
    texts = {}
    for line in out.splitlines():
        m = re.match(r"\s+(-\S+|[a-z]\S*)(?: [A-Z]+(?:=\S+)?(?: \.\.\.)?)?(?: REQUIRED)?\s{2,}(.*)", line)
        if m:
            texts[m.group(1)] = m.group(2).strip()
    return texts


@pytest.mark.parametrize("name,options", [
    ("run", ["scenario", "--duration", "--set"]),
    ("shoot", ["model", "--qd1", "--guess", "--tol"]),
    ("linearize", ["model", "--state", "--tau", "--threads", "--full", "--input-step"]),
    ("lyapunov", ["model", "--state", "--duration", "--transient"]),
    ("sweep", ["scenario", "--vary", "--samples", "--seed", "--threads", "--duration"]),
    ("render", ["scenario", "--fps", "--from", "--size", "--snapshot", "--plots", "--style",
                "--stick-instants", "--stick-every", "--scene", "--trail", "--compare"]),
    ("stick", ["scenario", "--instants", "--size"]),
])
def test_help_says_what_the_command_lines_help_says(name, options):
    """both show the library's own text of each argument; the command line adds its syntax"""
    doc = " ".join(getattr(gymsim, name).__doc__.split())
    texts = option_texts(name)
    for o in options:
        key = next(k for k in texts if k == o or k.endswith("," + o))
        text = " ".join(texts[key].split())
        text = re.sub(r"(, comma-separated| *; as m,I,l,a|, as (name=value|WxH|I/N)|: NAME=LO:HI).*$",
                      "", text)
        assert text and text in doc, (name, o, text)


# --- Python that fits Python: paths, MJCF text, numpy values, messages, signatures, columns ---

def test_a_scenario_is_a_str_bytes_pathlike_or_mjcf_text(tmp_path, monkeypatch):
    import pathlib
    expected = gymsim.run(ACROBOT, duration=0.2).summary["final_state"]
    for given in (pathlib.Path(ACROBOT), ACROBOT.encode()):
        assert gymsim.run(given, duration=0.2).summary["final_state"] == expected
    # genmodel's text runs as it is; the text's includes resolve from the working directory
    text = gymsim.genmodel([[1, 0.1, 0.5, 0.25], [1, 0.1, 0.5, 0.25]], convention="chain")
    assert gymsim.run(text, duration=0.2).summary["status"] == "ok"
    # a scenario's text with its include (<include file="../acrobot.xml"/>), run from a folder
    # where that include resolves: a copy of models/ in the test's own folder
    import shutil
    shutil.copytree(os.path.join(ROOT, "models"), tmp_path / "models")
    monkeypatch.chdir(tmp_path / "models" / "scenarios")
    with open(ACROBOT, encoding="utf-8") as f:
        including = f.read()
    assert gymsim.run(including, duration=0.2).summary["final_state"] == expected
    assert not [f for f in os.listdir(".") if f.startswith(".gymsim-text-")]  # removed after
    assert gymsim.shoot(pathlib.Path(GRM1), 7.5)["period"] > 0
    with pytest.raises(TypeError, match="scenario must be a path"):
        gymsim.run(12)
    assert gymsim.models_dir().is_dir() and (gymsim.models_dir() / "gymnast-grm1.xml").exists()


def test_set_takes_numpy_values_and_names_the_key_of_a_wrong_one():
    plain = gymsim.run(FREE, duration=0.2, set={"initial.qvel.0": 7.0, "run.log_dt": 0.01})
    for value in (np.int64(7), np.float32(7), np.array(7.0), np.array(7)):
        r = gymsim.run(FREE, duration=0.2, set={"initial.qvel.0": value, "run.log_dt": 0.01})
        assert r.summary["final_state"] == plain.summary["final_state"]
    qvel = np.array(plain.summary["settings"]["initial.qvel"])
    v = gymsim.run(FREE, duration=0.2, set={"initial.qvel": qvel, "run.log_dt": 0.01})
    assert v.summary["final_state"] == plain.summary["final_state"]
    with pytest.raises(TypeError, match=r"set\['initial.qvel.0'\].*complex"):
        gymsim.run(FREE, duration=0.1, set={"initial.qvel.0": 1 + 2j})
    with pytest.raises(TypeError, match=r"set\['initial.qvel'\].*object"):
        gymsim.run(FREE, duration=0.1, set={"initial.qvel": [1, object(), 2]})
    with pytest.raises(ValueError, match=r"set\['initial.qvel'\].*shape \(2, 2\)"):
        gymsim.run(FREE, duration=0.1, set={"initial.qvel": np.zeros((2, 2))})
    with pytest.raises(TypeError, match="the key 3 is a int"):
        gymsim.run(FREE, duration=0.1, set={3: 1})
    with pytest.raises(TypeError, match="set must be a dict"):
        gymsim.run(FREE, duration=0.1, set=[("a", 1)])


def test_a_laws_wrong_answer_is_named_by_its_shape_and_a_pulse_needs_a_duration():
    with pytest.raises(ValueError, match=r"at step 0 .* of shape \(1, 2\).*shape \(2,\)"):
        gymsim.run(FREE, duration=0.1, controller=lambda t, q, qd: np.zeros((1, 2)))

    class Pulses:
        def __init__(self, duration):
            self.duration = duration

        def section(self, k, t, qpos, qvel):
            return np.ones(2), self.duration

    for duration in (0.0, -1.0):
        with pytest.raises(ValueError, match=r"pulse at section crossing 1 .* lasts .* > 0"):
            gymsim.run(FREE, duration=3, controller=Pulses(duration))


def test_every_function_has_a_signature_and_python_docs():
    import inspect
    for name in ("run", "shoot", "linearize", "lyapunov", "genmodel", "sweep", "render", "stick"):
        f = getattr(gymsim, name)
        signature = inspect.signature(f)
        assert list(signature.parameters)[0] in ("scenario", "model", "links"), name
        assert re.search(r"(?<![\w-])--[a-z]", f.__doc__) is None, (name, f.__doc__)
        assert "comma-separated" not in f.__doc__ and "(repeatable)" not in f.__doc__, name
    assert inspect.signature(gymsim.run).parameters["unwrap"].default is False
    assert inspect.signature(gymsim.Sim).parameters["set"].kind == inspect.Parameter.KEYWORD_ONLY
    with pytest.raises(TypeError, match="unexpected keyword argument 'nope'"):
        gymsim.run(FREE, nope=1)


def test_the_trajectory_has_the_csvs_named_columns_and_unwraps(tmp_path):
    out = str(tmp_path / "run")
    cli("run", DDFC, "--duration", "3", "--out", out)
    csv_columns = read_csv(os.path.join(out, "trajectory.csv"))
    r = gymsim.run(DDFC, duration=3)
    for name, column in csv_columns.items():
        assert np.allclose(r.trajectory[name], column, rtol=0, atol=1e-12), name
    assert r.trajectory["revolutions"][-1] >= 2  # the giant swing turned over
    u = gymsim.run(DDFC, duration=3, unwrap=True)
    turned = u.trajectory["q1"] - r.trajectory["q1"]
    assert np.allclose(turned, 2 * math.pi * r.trajectory["revolutions"], rtol=0, atol=1e-12)
    assert np.all(np.diff(u.trajectory["q1"]) > 0)  # a giant swing's q1 only grows
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError):
            r.to_pandas()
    else:
        frame = r.to_pandas()
        assert np.array_equal(frame["q1"], r.trajectory["q1"]) and "qpos" not in frame


def test_sim_steps_a_scenario_with_its_controller_as_run_does():
    s = gymsim.Sim(ACROBOT)
    assert s.timestep == 0.001
    s.step(20000)
    run = gymsim.run(ACROBOT, duration=20)
    assert np.allclose(np.concatenate([s.qpos, s.qvel]), run.summary["final_state"], rtol=0,
                       atol=1e-9)
    assert s.summary()["steps"] == run.summary["steps"]
    # the model.* parameters are the plant's, in a Sim as in a run (the second link 10 % heavier
    # moves the state at 5 s by 0.086 rad)
    heavy = {"model.link2.mass": 1.1}
    h = gymsim.Sim(ACROBOT, set=heavy)
    h.step(5000)
    run_heavy = gymsim.run(ACROBOT, duration=5, set=heavy)
    assert np.allclose(np.concatenate([h.qpos, h.qvel]), run_heavy.summary["final_state"],
                       rtol=0, atol=1e-9)
    assert not np.allclose(h.qpos, gymsim.run(ACROBOT, duration=5).summary["final_state"][:2],
                           rtol=0, atol=1e-3)
    d = gymsim.Sim(os.path.join(ROOT, "models", "scenarios", "ddfc-grm2-fast.xml"))
    while not d.converged and d.t < 120:
        d.step(500)
    assert d.converged and d.step_norm < 1e-6 and d.sections > 10
    with pytest.raises(ValueError, match="controller"):
        gymsim.Sim(ACROBOT, set={"controller": "nope"})


def test_the_design_as_arrays_gives_back_its_closed_loop_spectrum():
    d = gymsim.design(os.path.join(ROOT, "models", "scenarios", "ddfc-grm2.xml"))
    A, B, c = d["A"], d["B"], d["compensator"]
    n, m = B.shape
    assert A.shape == (n, n) and d["K"].shape[0] == m
    assert d["section_A"].shape == (len(d["coordinates"]),) * 2
    assert d["projection"].shape == (n, len(d["coordinates"]))
    # eq. (26) from the arrays alone: the spectrum the design reports, to the solver's accuracy
    mu, Ah, Bh, Ch, Dh = c["mu"], c["Ahat"], c["Bhat"], c["Chat"], c["Dhat"]
    nh = Ah.shape[0]
    Ac = np.block([[A + mu * B @ Dh, -mu * B @ Dh, B @ Ch],
                   [np.eye(n), np.zeros((n, n)), np.zeros((n, nh))],
                   [mu * Bh, -mu * Bh, Ah]])
    ours = np.sort_complex(np.linalg.eigvals(Ac))
    theirs = np.sort_complex(d["closed_loop_spectrum"])
    # the eigenvalues at 0 form a Jordan block (the delayed difference's), which double rounding
    # (|A_c| eps ~ 1e-12) moves by its square root, ~1e-6: they are compared as a cluster, the
    # others to 1e-8 (measured: 4e-13)
    zero = 1e-5
    assert np.sum(abs(ours) < zero) == np.sum(abs(theirs) < zero) > 0
    assert np.allclose(ours[abs(ours) >= zero], theirs[abs(theirs) >= zero], rtol=0, atol=1e-8)
    assert max(abs(theirs)) == pytest.approx(d["spectral_radius"], abs=1e-12) and d["schur"]
    assert d["orbit"]["x0"].shape == (6,) and d["orbit"]["period"] > 0
    composite = gymsim.design(ACROBOT)
    assert composite["controller"] == "composite"
    poles = composite["targets"][0]["linearized_poles"]
    assert poles.dtype == complex and np.all(poles.real < 0)
    assert np.array_equal(composite["k"], [200, 6, 12, 8])  # composite-acrobot.xml's
