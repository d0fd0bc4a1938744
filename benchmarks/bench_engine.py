"""Benchmark: work against precision, this engine (RK4 and RK6) against jitcdde, and the ensemble call.

Problem: the paper's mode at tau = 0.00029 s (stable, so 1 s stays bounded), from rest, driven by a smooth
acceleration bump (100 m/s^2 from 1 ms for 2 ms); output at every 1e-5 s for 1 s of simulated time (steps
coarser than 1e-5 s output every step, at multiples of the reference's step). Error: max |x - x_ref| /
max |x_ref| over the output. Reference: this engine's sixth-order scheme at dt = 1.25e-6 s; its own error
is estimated from the run at twice the step (difference / 63), and it is checked against jitcdde at its
tightest tolerance and, in tests/test_simulate.py, against the independent method of steps (scipy's DOP853).

Methods, each a curve of error against wall time:
- this engine: RK4 with Hermite history (the default), RK4 with linear history (the paper's Simulink set-up),
  and RK6 with quintic Hermite history, at steps 1e-4 .. 1.25e-6 s (RK6 up to its limit, 4.5e-5 s here);
- jitcdde (envs/requirements-bench.txt), adaptive, with rtol 1e-3 .. 1e-11 and atol 1e-9 .. 1e-17 m swept;
  its Pareto front (the runs no other run beats in both error and time) is its curve; and jitcdde at fixed
  steps 1e-5 .. 2.5e-6 s. jitcdde integrates to every output time (its API: one call per output).
Every timed configuration: best of 5, the repeats interleaved across configurations (jitcdde's adaptive grid
first runs once to find its front, then its front runs 4 more times with the others). The speed-up at equal
accuracy is read at errors 1e-4, 1e-6 and 1e-8 by log-log interpolation along each front.
Writes results/benchmarks/engine.{json,md} and engine_work_precision.png.
"""

from __future__ import annotations

import os
import platform
import sys
import time
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import matplotlib.pyplot as plt  # noqa: E402
from bench_charts import best_time, cpu_model  # noqa: E402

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


def error(x, ref):
    return float(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))


def ours(scheme, history, dt):
    """A run of this engine, returned on the output grid (its every step if coarser than 1e-5 s)."""
    k = max(int(round(DT / dt)), 1)

    def run():
        return simulate(PAPER_MODE, TAU, T_END, dt, history, BUMP, scheme=scheme).x_m[::k]

    return run


def jitcdde_setup():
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
    dde = jitcdde(rhs, verbose=False, max_delay=TAU)
    dde.compile_C(verbose=False, simplify=False)
    compile_s = time.perf_counter() - start
    grid = np.arange(1, int(round(T_END / DT)) + 1) * DT

    def runner(**params):
        def run():
            dde.purge_past()
            dde.constant_past([0.0, 0.0], time=0.0)
            dde.set_integration_parameters(**params)
            dde.adjust_diff()
            return np.concatenate([[0.0], [dde.integrate(T)[0] for T in grid]])

        return run

    return runner, compile_s


def pareto(points):
    """The points (error, seconds, ...) that no other point beats in both, sorted by error."""
    front = []
    for p in sorted(points, key=lambda p: (p["seconds"], p["error"])):
        if not front or p["error"] < front[-1]["error"]:
            front.append(p)
    return sorted(front, key=lambda p: p["error"])


def time_at(front, target):
    """Seconds at error ``target`` along a front (log-log interpolation), or None outside its range."""
    errors = np.array([p["error"] for p in front])
    seconds = np.array([p["seconds"] for p in front])
    if len(front) == 0 or not (errors.min() <= target <= errors.max()):
        return None
    if len(front) == 1:
        return float(seconds[0])
    order = np.argsort(errors)
    return float(np.exp(np.interp(np.log(target), np.log(errors[order]), np.log(seconds[order]))))


def measure(configs, ref, repeats):
    """Best-of-``repeats`` seconds and the error of every config ({name: (family, settings, fn, dt)}),
    interleaved."""
    out = {}
    for _ in range(repeats):
        for name, (family, settings, fn, _dt) in configs.items():
            start = time.perf_counter()
            x = fn()
            seconds = time.perf_counter() - start
            if name not in out:
                spacing = DT if _dt is None else max(_dt, DT)  # the run's output spacing
                k = int(round(spacing / REF_DT))
                out[name] = {"family": family, **settings, "seconds": seconds, "error": error(x, ref[::k][: len(x)])}
            else:
                out[name]["seconds"] = min(out[name]["seconds"], seconds)
    return out


def main() -> int:
    warnings.filterwarnings("ignore", message="The target time is smaller than the current time")
    ref = simulate(PAPER_MODE, TAU, T_END, REF_DT, "quintic", BUMP, scheme="rk6").x_m
    half = simulate(PAPER_MODE, TAU, T_END, 2 * REF_DT, "quintic", BUMP, scheme="rk6").x_m
    ref_error = error(half, ref[::2]) / 63.0

    configs = {}
    for scheme, history, steps in (
        ("rk4", "hermite", (1e-4, 5e-5, 4e-5, 2e-5, 1e-5, 5e-6, 2.5e-6, 1.25e-6)),
        ("rk4", "linear", (4e-5, 2e-5, 1e-5, 5e-6, 2.5e-6)),
        ("rk6", "quintic", (4.5e-5, 4e-5, 3e-5, 2e-5, 1e-5, 5e-6, 2.5e-6)),
    ):
        family = f"this engine, {scheme} {history}"
        for dt in steps:
            fn = ours(scheme, history, dt)
            fn()  # compile
            configs[f"{family}, dt {dt:g}"] = (family, {"dt_s": dt}, fn, dt)
    jit = jitcdde_setup()
    compile_s = None
    if jit is not None:
        runner, compile_s = jit
        adaptive = {}
        for rtol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11):
            for atol in (1e-9, 1e-11, 1e-13, 1e-15, 1e-17):
                adaptive[f"jitcdde adaptive, rtol {rtol:g}, atol {atol:g}"] = (
                    "jitcdde adaptive",
                    {"rtol": rtol, "atol": atol},
                    runner(rtol=rtol, atol=atol, first_step=1e-6, max_step=1e-4),
                    None,
                )
        first = measure(adaptive, ref, 1)
        front_names = {p["name"] for p in pareto([dict(v, name=k) for k, v in first.items()])}
        for name in front_names:
            configs[name] = adaptive[name]
        for dt in (1e-5, 5e-6, 2.5e-6):
            configs[f"jitcdde fixed step, dt {dt:g}"] = (
                "jitcdde fixed step",
                {"dt_s": dt},
                runner(rtol=1e10, atol=1e10, first_step=dt, min_step=dt, max_step=dt),
                None,
            )
    runs = measure(configs, ref, REPEATS)
    if jit is not None:
        for name, r in first.items():  # the adaptive runs off the front: their single timing
            runs.setdefault(name, dict(r, off_front=True))

    families = sorted({r["family"] for r in runs.values()})
    fronts = {f: pareto([dict(r, name=n) for n, r in runs.items() if r["family"] == f]) for f in families}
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
            speedups[family][f"{e:g}"] = {
                "peer_s": peer,
                "rk4_s": time_at(fronts[ours_family], e),
                "rk6_s": time_at(fronts["this engine, rk6 quintic"], e),
                "vs_rk4": peer / time_at(fronts[ours_family], e) if peer and time_at(fronts[ours_family], e) else None,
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
        "reference": {"scheme": "rk6", "dt_s": DT / 8, "estimated_error": ref_error},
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
        tight = min((r for r in runs.values() if r["family"] == "jitcdde adaptive"), key=lambda r: r["error"])
        result["reference"]["jitcdde_tightest_error"] = tight["error"]
    write_json(OUT / "engine.json", result)

    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 4.6))
        for family in families:
            pts = sorted((r for r in runs.values() if r["family"] == family), key=lambda r: r["error"])
            if family == "jitcdde adaptive":
                ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], ".", color="0.7", ms=4)
                pts = fronts[family]
            ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], "o-", ms=4, label=family)
        for e in TARGETS:
            ax.axvline(e, color="0.85", lw=0.8, zorder=0)
        ax.set_xlabel("error, max |x - x_ref| / max |x_ref|")
        ax.set_ylabel("wall time (s), 1 s simulated")
        ax.set_title("Work against precision (grey: jitcdde runs off its Pareto front)")
        ax.legend(fontsize=7)
        fig.tight_layout()
    save_figure(fig, OUT / "engine_work_precision.png")

    lines = [
        "# Simulation engine benchmark: work against precision",
        "",
        "Machine: {processor}, {cpus} CPUs, {platform}, Python {python}, numpy {numpy}".format(**result["machine"]),
        "",
        f"Reference: RK6 at dt = {DT / 8:g} s, estimated error {ref_error:.1e}"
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
        "| peer | error | peer (s) | RK4 (s) | RK6 (s) | vs RK4 | vs the faster of ours |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    for family, by_e in speedups.items():
        for e, s in by_e.items():
            lines.append(
                f"| {family} | {e} | {fmt(s['peer_s'], '.4g')} | {fmt(s['rk4_s'], '.4g')} | {fmt(s['rk6_s'], '.4g')} | "
                f"{fmt(s['vs_rk4'], '.3g')} | {fmt(s['vs_best_of_ours'], '.3g')} |"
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
