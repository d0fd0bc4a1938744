"""Benchmark: work against precision under one output protocol, this engine (RK4 and RK6) against jitcdde.

Problem: the paper's mode at tau = 0.00029 s (stable, so 1 s stays bounded), from rest, driven by a smooth
acceleration bump (100 m/s^2 from 1 ms for 2 ms); the output is x at every 1e-5 s for 1 s of simulated time,
100 001 values, and every method produces all of them inside its timed region (issue 28's equal-output protocol).
Error: max |x - x_ref| / max |x_ref| over the whole output. Reference: this engine's sixth-order scheme at
dt = 1.25e-6 s; its own error is estimated from the run at twice the step (difference / 63), and it is checked
against the independent method of steps (scipy's DOP853, tests/method_of_steps.py) on the same output.

Methods, each a curve of error against wall time:
- this engine, RK4 with Hermite history (the default), RK4 with linear history (the paper's Simulink set-up)
  and RK6 with quintic Hermite history, at steps 4.5e-5 .. 1.25e-6 s: steps that divide the output spacing give
  it at every k-th step, coarser ones through the scheme's own history interpolant evaluated in compiled code
  (``simulate(..., output_dt_s=1e-5)``: quintic for RK6, cubic for RK4, linear for linear); a step that does
  not divide 1 s runs one step past it;
- jitcdde (envs/requirements-bench.txt), adaptive, its rtol 1e-3 .. 1e-11 and atol 1e-9 .. 1e-17 m swept and its
  Pareto front (the runs no other run beats in both error and time) taken, three ways:
  - one ``integrate`` call per output time (its documented way to a dense record);
  - its cheapest dense output: one ``integrate`` call per chunk of one delay (max_delay, the past it keeps, is
    one chunk), then its cubic Hermite anchors evaluated at the chunk's output times with numpy (the anchors read
    straight from its C extension, ``DDE.get_full_state``: ``get_state`` copies them into a spline object
    first, ten times slower);
  - stepping only, one call and no output at all: the lower bound of any use of jitcdde (plotted at the error
    of the same settings' dense output);
- jitcdde at fixed steps 1e-5 .. 2.5e-6 s, one call per output.
Every timed configuration: best of 5, the repeats interleaved across configurations (jitcdde's adaptive grids
first run once to find their fronts, then the fronts run 4 more times with the others). The speed-up at equal
accuracy is read at errors 1e-4, 1e-6 and 1e-8 by log-log interpolation along each front (past its loosest run,
that run's time: the cheapest run that meets the target).
Writes results/benchmarks/engine.{json,md} and engine_work_precision.png.
"""

from __future__ import annotations

import os
import pickle
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import matplotlib.pyplot as plt  # noqa: E402
from bench_charts import best_time, cpu_model  # noqa: E402
from method_of_steps import method_of_steps  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters  # noqa: E402
from squeal_delay.plotting.style import STYLE, save_figure
from squeal_delay.simulation.inputs import Excitation
from squeal_delay.simulation.simulate import simulate, simulate_ensemble

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
TAU = 0.00029
T_END = 1.0
DT = 1e-5
BUMP = Excitation(100.0, 0.001, 0.002, "smooth")
WN = PAPER_MODE.natural_frequency_rad_s
N = PAPER_MODE.damping_rate_1_s
KN = PAPER_MODE.coupling_per_s2
TARGETS = (1e-4, 1e-6, 1e-8)
REF_DT = DT / 8  # the reference's step: every run's output times are multiples of it
REPEATS = 5
#: jitcdde's dense output integrates in chunks of this many delays, then reads the chunk off its anchors (the
#: past it keeps, max_delay, is one chunk: a longer past slows its steps and its get_state)
CHUNKS_OF_DELAY = 1


def error(x, ref):
    return float(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))


def ours(scheme, history, dt):
    """A run of this engine, returned at every 1e-5 s (its steps' interpolant between coarser steps)."""

    span = T_END if abs(T_END / dt - round(T_END / dt)) < 1e-9 else T_END + dt  # steps that reach 1 s
    n = int(round(T_END / DT)) + 1

    def run():
        return simulate(PAPER_MODE, TAU, span, dt, history, BUMP, scheme=scheme, output_dt_s=DT).x_m[:n]

    return run


def jitcdde_setup():
    """jitcdde's three ways to the output (None if it is not installed), and its compile time."""
    try:
        import symengine as se
        from jitcdde import jitcdde, t, y
    except ImportError:
        return None
    u = 2 * (t - BUMP.start_s) / BUMP.width_s - 1
    bump = se.Piecewise(
        (BUMP.amplitude_m_s2 * se.exp(1 - 1 / (1 - u**2)), se.And(t > BUMP.start_s, t < BUMP.start_s + BUMP.width_s)),
        (0, True),
    )
    rhs = [y(1), -2 * N * y(1) - WN**2 * y(0) + KN * y(0, t - TAU) + bump]
    start = time.perf_counter()
    per_call = jitcdde(rhs, verbose=False, max_delay=TAU)
    per_call.compile_C(verbose=False, simplify=False)
    compile_s = time.perf_counter() - start
    chunked = jitcdde(rhs, verbose=False, max_delay=CHUNKS_OF_DELAY * TAU)  # keeps the past of one chunk
    chunked.compile_C(verbose=False, simplify=False)
    grid = np.arange(int(round(T_END / DT)) + 1) * DT
    ends = np.append(np.arange(CHUNKS_OF_DELAY * TAU, T_END, CHUNKS_OF_DELAY * TAU), T_END)
    cut = np.searchsorted(grid, ends, side="right")

    def fresh(dde, params):
        dde.purge_past()
        dde.constant_past([0.0, 0.0], time=0.0)
        dde.set_integration_parameters(**params)
        dde.adjust_diff()

    def one_call_per_output(**params):
        def run():
            fresh(per_call, params)
            return np.concatenate([[0.0], [per_call.integrate(T)[0] for T in grid[1:]]])

        return run

    def dense(**params):
        def run():
            fresh(chunked, params)
            out = np.empty(len(grid))
            lo = 0
            for end, hi in zip(ends, cut):
                chunked.integrate(end)
                out[lo:hi] = cubic_hermite(chunked.DDE.get_full_state(), grid[lo:hi])
                lo = hi
            return out

        return run

    def stepping_only(**params):
        def run():
            fresh(per_call, params)
            return per_call.integrate(T_END)

        return run

    return {"per output": one_call_per_output, "dense": dense, "stepping": stepping_only}, compile_s


def cubic_hermite(anchors, times):
    """x at ``times`` from jitcdde's anchors (time, state, derivative): its own cubic Hermite interpolant,
    evaluated for all times at once."""
    at = np.array([a[0] for a in anchors])
    xs = np.array([a[1][0] for a in anchors])
    vs = np.array([a[2][0] for a in anchors])
    i = np.clip(np.searchsorted(at, times, side="right") - 1, 0, len(at) - 2)
    q = at[i + 1] - at[i]
    s = (times - at[i]) / q
    a, b, c, d = xs[i], vs[i] * q, xs[i + 1], vs[i + 1] * q
    return (1 - s) * ((1 - s) * (b * s + (a - c) * (2 * s + 1)) - d * s**2) + c


def pareto(points):
    """The points (error, seconds, ...) that no other point beats in both, sorted by error."""
    front = []
    for p in sorted(points, key=lambda p: (p["seconds"], p["error"])):
        if not front or p["error"] < front[-1]["error"]:
            front.append(p)
    return sorted(front, key=lambda p: p["error"])


def time_at(front, target):
    """Seconds at error ``target`` along a front: log-log interpolation between the runs on either side of it;
    past the front's loosest run, that run's time (the cheapest run that meets the target: every looser run
    took longer, or it would be on the front); None where the front does not get down to the target."""
    if len(front) == 0:
        return None
    errors = np.array([p["error"] for p in front])
    seconds = np.array([p["seconds"] for p in front])
    if target < errors.min():
        return None
    if target >= errors.max():
        return float(seconds[np.argmax(errors)])
    order = np.argsort(errors)
    return float(np.exp(np.interp(np.log(target), np.log(errors[order]), np.log(seconds[order]))))


def timed(fn):
    """fn's result and its seconds."""
    start = time.perf_counter()
    x = fn()
    return x, time.perf_counter() - start


def timed_apart(fn):
    """:func:`timed` in a forked child, which exits after: jitcdde's ``get_full_state`` leaks the anchors it
    returns (1.9 GB a run at rtol 1e-11), and 45 dense runs in one process exhausted the machine's 24 GB."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: time the run, send it, exit without cleaning up
        os.close(read)
        with os.fdopen(write, "wb") as out:
            pickle.dump(timed(fn), out)
        os._exit(0)
    os.close(write)
    with os.fdopen(read, "rb") as got:
        result = pickle.load(got)
    os.waitpid(pid, 0)
    return result


def measure(configs, ref, repeats, errors=None):
    """Best-of-``repeats`` seconds and the error of every config ({name: (family, settings, fn)}), interleaved.
    A config whose output is not the whole grid (stepping only) takes its error from ``errors`` by name.
    jitcdde's dense output and its stepping alone (one call over the whole run, which holds its whole past until
    it returns) run in a child process each time (:func:`timed_apart`)."""
    out = {}
    for _ in range(repeats):
        for name, (family, settings, fn) in configs.items():
            x, seconds = (timed_apart if family in (FAMILIES["dense"], FAMILIES["stepping"]) else timed)(fn)
            if name not in out:
                if np.size(x) == len(ref):
                    err = error(np.asarray(x), ref)
                else:
                    err = errors[name.replace("stepping only", "dense output")]
                out[name] = {"family": family, **settings, "seconds": seconds, "error": err}
            else:
                out[name]["seconds"] = min(out[name]["seconds"], seconds)
    return out


FAMILIES = {
    "per output": "jitcdde, one call per output",
    "dense": "jitcdde, dense output (one call per delay, its Hermite anchors)",
    "stepping": "jitcdde, stepping only (no output; lower bound)",
}
NAMES = {"per output": "per output", "dense": "dense output", "stepping": "stepping only"}


def main() -> int:
    warnings.filterwarnings("ignore", message="The target time is smaller than the current time")
    ref = simulate(PAPER_MODE, TAU, T_END, REF_DT, "quintic", BUMP, scheme="rk6", output_dt_s=DT).x_m
    half = simulate(PAPER_MODE, TAU, T_END, 2 * REF_DT, "quintic", BUMP, scheme="rk6", output_dt_s=DT).x_m
    ref_error = error(half, ref) / 63.0
    start = time.perf_counter()
    dop853 = method_of_steps(PAPER_MODE, TAU, np.arange(len(ref)) * DT, BUMP)
    dop853_s = time.perf_counter() - start
    print(
        f"reference: RK6 at {REF_DT:g} s, estimated error {ref_error:.1e}; DOP853 method of steps "
        f"{error(dop853, ref):.1e} from it ({dop853_s:.0f} s)"
    )

    configs = {}
    for scheme, history, steps in (
        ("rk4", "hermite", (4e-5, 2.5e-5, 2e-5, 1.25e-5, 1e-5, 5e-6, 2.5e-6, 1.25e-6)),
        ("rk4", "linear", (4e-5, 2e-5, 1e-5, 5e-6, 2.5e-6)),
        ("rk6", "quintic", (4.5e-5, 4e-5, 3.2e-5, 2.5e-5, 2e-5, 1.6e-5, 1.25e-5, 1e-5, 5e-6, 2.5e-6)),
    ):
        family = f"this engine, {scheme} {history}"
        for dt in steps:
            fn = ours(scheme, history, dt)
            fn()  # compile
            configs[f"{family}, dt {dt:g}"] = (family, {"dt_s": dt}, fn)
    jit = jitcdde_setup()
    compile_s = None
    first = {}
    if jit is not None:
        ways, compile_s = jit
        adaptive = {}
        for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11):
            for atol in (1e-9, 1e-11, 1e-13, 1e-15, 1e-17):
                params = {"rtol": rtol, "atol": atol, "first_step": 1e-6, "max_step": 1e-4}
                for way in ("per output", "dense"):
                    adaptive[f"jitcdde {NAMES[way]}, rtol {rtol:g}, atol {atol:g}"] = (
                        FAMILIES[way],
                        {"rtol": rtol, "atol": atol},
                        ways[way](**params),
                    )
        first = measure(adaptive, ref, 1)
        for way in ("per output", "dense"):
            front = pareto([dict(v, name=k) for k, v in first.items() if v["family"] == FAMILIES[way]])
            for p in front:
                configs[p["name"]] = adaptive[p["name"]]
                if way == "dense":  # stepping alone with the same settings
                    name = p["name"].replace("dense output", "stepping only")
                    configs[name] = (
                        FAMILIES["stepping"],
                        {"rtol": p["rtol"], "atol": p["atol"]},
                        ways["stepping"](rtol=p["rtol"], atol=p["atol"], first_step=1e-6, max_step=1e-4),
                    )
        for dt in (1e-5, 5e-6, 2.5e-6):
            configs[f"jitcdde fixed step, dt {dt:g}"] = (
                "jitcdde fixed step, one call per output",
                {"dt_s": dt},
                ways["per output"](rtol=1e10, atol=1e10, first_step=dt, min_step=dt, max_step=dt),
            )
    errors = {k: v["error"] for k, v in first.items()}
    runs = measure(configs, ref, REPEATS, errors)
    for name, r in first.items():  # the adaptive runs off the fronts: their single timing
        runs.setdefault(name, dict(r, off_front=True))

    families = sorted({r["family"] for r in runs.values()})
    fronts = {
        f: pareto([dict(r, name=n) for n, r in runs.items() if r["family"] == f and not r.get("off_front")])
        for f in families
    }
    ours_family = "this engine, rk4 hermite"
    best_ours = {
        e: min((t for f in families if f.startswith("this engine") for t in [time_at(fronts[f], e)] if t), default=None)
        for e in TARGETS
    }
    speedups = {}
    for family in families:
        if family.startswith("this engine"):
            continue
        speedups[family] = {}
        for e in TARGETS:
            peer = time_at(fronts[family], e)
            rk4 = time_at(fronts[ours_family], e)
            rk6 = time_at(fronts["this engine, rk6 quintic"], e)
            speedups[family][f"{e:g}"] = {
                "peer_s": peer,
                "rk4_s": rk4,
                "rk6_s": rk6,
                "vs_rk4": peer / rk4 if peer and rk4 else None,
                "vs_rk6": peer / rk6 if peer and rk6 else None,
                "vs_best_of_ours": peer / best_ours[e] if peer and best_ours[e] else None,
            }

    modes = [ModeParameters(1500.0, 0.005, k) for k in np.linspace(2e7, 4e7, 64)]
    rates = ModeArrays.of(*modes)
    one_call = best_time(lambda: simulate_ensemble(rates, np.full(64, TAU), 0.2, DT, "hermite", BUMP), 3, True)
    one_by_one = best_time(lambda: [simulate(m, TAU, 0.2, DT, "hermite", BUMP) for m in modes], 3, True)
    result = {
        "machine": {
            "processor": cpu_model(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
            "python": sys.version.split()[0],
            "numpy": np.__version__,
        },
        "problem": {"delay_s": TAU, "duration_s": T_END, "output_dt_s": DT, "excitation": "smooth bump 100 m/s^2"},
        "reference": {
            "scheme": "rk6",
            "dt_s": DT / 8,
            "estimated_error": ref_error,
            "dop853_method_of_steps_error": error(dop853, ref),
            "dop853_s": dop853_s,
        },
        "protocol": "every method returns x at every 1e-5 s over 1 s (100 001 values) inside its timed region",
        "jitcdde_compile_s": compile_s,
        "runs": runs,
        "fronts": {f: [p["name"] for p in front] for f, front in fronts.items()},
        "speedup_at_equal_error": speedups,
        "ensemble_64_runs_0.2_s": {
            "one_call_s": one_call,
            "one_by_one_s": one_by_one,
            "speedup": one_by_one / one_call,
        },
    }
    if jit is not None:
        tight = min((r for r in runs.values() if r["family"] == FAMILIES["per output"]), key=lambda r: r["error"])
        result["reference"]["jitcdde_tightest_error"] = tight["error"]
    write_json(OUT / "engine.json", result)

    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 4.6))
        for family in families:
            pts = sorted((r for r in runs.values() if r["family"] == family), key=lambda r: r["error"])
            if any(r.get("off_front") for r in pts):
                ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], ".", color="0.7", ms=4)
                pts = fronts[family]
            ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], "o-", ms=4, label=family)
        for e in TARGETS:
            ax.axvline(e, color="0.85", lw=0.8, zorder=0)
        ax.set_xlabel("error, max |x - x_ref| / max |x_ref|")
        ax.set_ylabel("wall time (s), 1 s simulated, output every 1e-5 s")
        ax.set_title("Work against precision, equal output (grey: jitcdde runs off its fronts)")
        ax.legend(fontsize=7)
        fig.tight_layout()
    save_figure(fig, OUT / "engine_work_precision.png")

    lines = [
        "# Simulation engine benchmark: work against precision",
        "",
        "Machine: {processor}, {cpus} CPUs, {platform}, Python {python}, numpy {numpy}".format(**result["machine"]),
        "",
        "Protocol: every method returns x at every 1e-5 s over 1 s (100 001 values) inside its timed region.",
        "",
        f"Reference: RK6 at dt = {DT / 8:g} s, estimated error {ref_error:.1e}; DOP853's method of steps differs "
        f"from it by {error(dop853, ref):.1e}"
        + (
            f"; jitcdde's tightest run differs from it by {result['reference']['jitcdde_tightest_error']:.1e}."
            if jit
            else "."
        ),
        (f"jitcdde's compilation (once): {compile_s:.1f} s, not counted below." if jit else "jitcdde not installed."),
        "",
        "| run | time (s) | error |",
        "|---|---:|---:|",
        *(f"| {n} | {r['seconds']:.4g} | {r['error']:.2e} |" for n, r in runs.items() if not r.get("off_front")),
        "",
        "Speed-up at equal error (peer's time over ours along the fronts; '-' where a front does not reach it):",
        "",
        "| peer | error | peer (s) | RK4 (s) | RK6 (s) | vs RK4 | vs RK6 | vs the faster of ours |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    for family, by_e in speedups.items():
        for e, s in by_e.items():
            lines.append(
                f"| {family} | {e} | {fmt(s['peer_s'], '.4g')} | {fmt(s['rk4_s'], '.4g')} | {fmt(s['rk6_s'], '.4g')} | "
                f"{fmt(s['vs_rk4'], '.3g')} | {fmt(s['vs_rk6'], '.3g')} | {fmt(s['vs_best_of_ours'], '.3g')} |"
            )
    e = result["ensemble_64_runs_0.2_s"]
    lines += [
        "",
        f"Ensemble of 64 runs of 0.2 s: one call {e['one_call_s']:.3f} s, one by one {e['one_by_one_s']:.3f} s "
        f"({e['speedup']:.2f}x).",
    ]
    write_text(OUT / "engine.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
