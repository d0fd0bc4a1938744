"""Benchmark: the simulation engine against jitcdde and ddeint on one problem, with accuracies.

Problem: the paper's mode at tau = 0.00029 s (stable, so 1 s stays bounded), from rest, driven by a smooth
acceleration bump (100 m/s^2 from 1 ms for 2 ms); output at every 1e-5 s for 1 s of simulated time.
Reference: this engine (Hermite history) at dt = 2.5e-6 and 1.25e-6 s, Richardson-extrapolated for
fourth order. Errors are max |x - x_ref| / max |x_ref| over the output grid.

Peers (the optional `bench` extra, envs/requirements-bench.txt): jitcdde with steps fixed at 1e-5 s and
adaptive at rtol 1e-8; ddeint (scipy odeint with interpolated past), on the first 0.05 s only, being slow.
Also: an ensemble of 64 runs in one call against 64 single calls. Writes results/benchmarks/engine.{json,md}.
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

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model import PAPER_MODE, ModeArrays, ModeParameters  # noqa: E402
from squeal_delay.simulate import Excitation, simulate, simulate_ensemble  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
TAU = 0.00029
T_END = 1.0
DT = 1e-5
BUMP = Excitation(100.0, 0.001, 0.002, "smooth")
WN = PAPER_MODE.natural_frequency_rad_s
N = PAPER_MODE.damping_rate_1_s
KN = PAPER_MODE.coupling_per_s2


def best(fn, repeats=5):
    return best_time(fn, repeats, warm_up=True)


def error(x, ref):
    return float(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))


def reference():
    fine = simulate(PAPER_MODE, TAU, T_END, DT / 8, "hermite", BUMP).x_m[::8]
    coarse = simulate(PAPER_MODE, TAU, T_END, DT / 4, "hermite", BUMP).x_m[::4]
    return fine + (fine - coarse) / 15.0


def engine(history):
    run = lambda: simulate(PAPER_MODE, TAU, T_END, DT, history, BUMP)  # noqa: E731
    seconds = best(run)
    return seconds, run().x_m


def jitcdde_runs(ref):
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
    results = {}
    for name, params in {
        "jitcdde fixed step 1e-5": dict(rtol=1e10, atol=1e10, first_step=DT, min_step=DT, max_step=DT),
        "jitcdde adaptive rtol 1e-8": dict(rtol=1e-8, atol=1e-14, first_step=1e-6, max_step=1e-4),
    }.items():
        seconds = float("inf")
        for _ in range(3):  # best of three, as for the engine
            dde.purge_past()
            dde.constant_past([0.0, 0.0], time=0.0)
            dde.set_integration_parameters(**params)
            dde.adjust_diff()
            start = time.perf_counter()
            x = np.concatenate([[0.0], [dde.integrate(T)[0] for T in grid]])
            seconds = min(seconds, time.perf_counter() - start)
        results[name] = {"seconds": seconds, "steps": len(grid), "error": error(x, ref), "compile_s": compile_s}
    return results


def ddeint_run(ref):
    try:
        from ddeint import ddeint
    except ImportError:
        return None
    from squeal_delay.reference import _pulse

    end = 0.05
    grid = np.arange(0, int(round(end / DT)) + 1) * DT

    def model(Y, tt):
        x, v = Y(tt)
        xd = Y(tt - TAU)[0] if tt > TAU else 0.0
        return np.array([v, -2 * N * v - WN**2 * x + KN * xd + _pulse(tt, BUMP)])

    start = time.perf_counter()
    sol = ddeint(model, lambda tt: np.zeros(2), grid)
    seconds = time.perf_counter() - start
    return {
        "ddeint (first 0.05 s)": {
            "seconds": seconds,
            "steps": len(grid) - 1,
            "error": error(sol[:, 0], ref[: len(grid)]),
        }
    }


def main() -> int:
    warnings.filterwarnings("ignore", message="The target time is smaller than the current time")
    ref = reference()
    steps = int(round(T_END / DT))
    rows = {}
    for history in ("hermite", "linear"):
        seconds, x = engine(history)
        rows[f"this engine, {history} history"] = {"seconds": seconds, "steps": steps, "error": error(x, ref)}
    for extra in (jitcdde_runs(ref), ddeint_run(ref)):
        if extra:
            rows.update(extra)
    for r in rows.values():
        r["steps_per_s"] = r["steps"] / r["seconds"]
    ours = rows["this engine, hermite history"]["steps_per_s"]
    for r in rows.values():
        r["engine_speedup"] = ours / r["steps_per_s"]
    # At equal or better accuracy: refine this engine's step (dt / k, output kept on the 1e-5 s grid) until
    # its error is no larger than the peer's, and compare times.
    for name, r in rows.items():
        if name.startswith("this engine"):
            continue
        for k in range(1, 9):
            x = simulate(PAPER_MODE, TAU, T_END, DT / k, "hermite", BUMP).x_m[::k]
            if error(x, ref) <= r["error"]:
                seconds = best(lambda k=k: simulate(PAPER_MODE, TAU, T_END, DT / k, "hermite", BUMP), 3)
                r["engine_at_equal_accuracy"] = {
                    "dt_s": DT / k,
                    "seconds": seconds,
                    "error": error(x, ref),
                    "speedup": r["seconds"] * (steps / r["steps"]) / seconds,
                }
                break

    modes = [ModeParameters(1500.0, 0.005, k) for k in np.linspace(2e7, 4e7, 64)]
    delays = np.full(64, TAU)
    rates = ModeArrays.of(*modes)
    one_call = best(lambda: simulate_ensemble(rates, delays, 0.2, DT, "hermite", BUMP), 3)
    one_by_one = best(lambda: [simulate(m, TAU, 0.2, DT, "hermite", BUMP) for m in modes], 3)
    result = {
        "machine": {
            "processor": cpu_model(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
            "python": sys.version.split()[0],
            "numpy": np.__version__,
        },
        "problem": {"delay_s": TAU, "duration_s": T_END, "dt_s": DT, "excitation": "smooth bump 100 m/s^2, 1-3 ms"},
        "runs": rows,
        "ensemble_64_runs_0.2_s": {
            "one_call_s": one_call,
            "one_by_one_s": one_by_one,
            "speedup": one_by_one / one_call,
        },
    }
    write_json(OUT / "engine.json", result)
    lines = [
        "# Simulation engine benchmark",
        "",
        "Machine: {processor}, {cpus} CPUs, {platform}, Python {python}, numpy {numpy}".format(**result["machine"]),
        "",
        "| integrator | steps | time (s) | steps per second | error vs reference | engine faster by | "
        "engine at equal or better accuracy |",
        "|---|---:|---:|---:|---:|---:|---|",
    ]
    for name, r in rows.items():
        eq = r.get("engine_at_equal_accuracy")
        eq_text = f"dt = {eq['dt_s']:.3g} s: {eq['seconds']:.4g} s, {eq['speedup']:.3g}x faster" if eq else ""
        lines.append(
            f"| {name} | {r['steps']} | {r['seconds']:.4g} | {r['steps_per_s']:.3g} | {r['error']:.2e} | "
            f"{r['engine_speedup']:.3g}x | {eq_text} |"
        )
    e = result["ensemble_64_runs_0.2_s"]
    lines += [
        "",
        "ddeint's solver (scipy's vode, behind scipy.integrate.ode) steps over an excitation that starts from rest:",
        "its output stays at zero here, hence the error of 1; its time is still its cost per output step.",
        "",
        f"Ensemble of 64 runs of 0.2 s: one call {e['one_call_s']:.3f} s, one by one "
        f"{e['one_by_one_s']:.3f} s ({e['speedup']:.2f}x).",
    ]
    write_text(OUT / "engine.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
