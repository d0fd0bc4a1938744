"""Benchmark: the engine for n degrees of freedom (squeal_delay.simulation.coupled) against the one-mode engine, and
at n = 10 against the cost of its matrix-vector products alone.

Runs: 1 s of simulated time at dt = 1e-6 s (1e6 steps), a constant delay of 0.3 ms, a rectangular pulse, RK4 with
Hermite history and RK6 with quintic history, each best of 5 with the configurations interleaved:

- the one-mode engine (``simulate``) on the paper's mode, linear;
- the n-DOF engine on the same mode as n = 1, and on models of n = 2, 4 and 10 degrees of freedom (independent
  modes behind random transforms, full matrices), linear and, for n = 2, with one contact;
- the matrix-vector bound at n = 10: a compiled loop doing only the products the engine needs per step (three
  n x n products per acceleration, M^-1 C x', M^-1 K x and M^-1 D x(t - tau), and as many accelerations a step as
  the scheme has stages: the first stage is the previous step's end), with no history, no pulse and no storage.

Writes results/benchmarks/coupled_engine.{json,md}.
"""

from __future__ import annotations

import math
import platform
import sys
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.contacts import Contact  # noqa: E402
from squeal_delay.model.coupled import CoupledModel  # noqa: E402
from squeal_delay.model.mode import PAPER_MODE  # noqa: E402
from squeal_delay.simulation.coupled import ForcePulse, coupled_simulate  # noqa: E402
from squeal_delay.simulation.inputs import Excitation  # noqa: E402
from squeal_delay.simulation.simulate import simulate  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
DT, DURATION, TAU, REPEATS = 1e-6, 1.0, 3e-4, 5
STEPS = int(round(DURATION / DT))
STAGES = {"rk4": 4, "rk6": 7}


def hidden(n: int, seed: int) -> CoupledModel:
    """n modes of 1.2 .. 3 kHz, lightly damped and stable at tau = 0.3 ms, behind random transforms."""
    rng = np.random.default_rng(seed)
    f = np.linspace(1200.0, 3000.0, n)
    w = 2 * math.pi * f
    c0, k0, d0 = np.diag(2 * 0.02 * w), np.diag(w**2), np.diag(0.001 * w**2)
    p = np.eye(n) + 0.3 * rng.standard_normal((n, n)) / math.sqrt(n)
    q = np.eye(n) + 0.3 * rng.standard_normal((n, n)) / math.sqrt(n)
    return CoupledModel(p @ q, p @ c0 @ q, p @ k0 @ q, p @ d0 @ q)


@numba.njit(cache=True)
def _matvec_bound(steps, stages, cm, km, dm, out):
    """Only the products: per stage y = -cm v - km x + dm xd, the state advanced by a tenth of y (kept bounded)."""
    n = cm.shape[0]
    x = np.ones(n) * 1e-6
    v = np.zeros(n)
    y = np.zeros(n)
    for _ in range(steps):
        for _ in range(stages):
            for i in range(n):
                s = 0.0
                for j in range(n):
                    s += dm[i, j] * x[j] - km[i, j] * x[j] - cm[i, j] * v[j]
                y[i] = s
            for i in range(n):
                v[i] = 0.5 * v[i] + 1e-12 * y[i]
                x[i] = 0.5 * x[i] + 1e-12 * v[i]
    out[0] = x[0]


def main() -> int:
    import time

    pulse = Excitation(100.0, 0.01, 1e-4)
    force = ForcePulse(0, 100.0, 0.01, 1e-4)
    paper = CoupledModel.from_mode(PAPER_MODE)
    two = hidden(2, 2)
    kappa = 1e7
    contact = Contact((1.0, 0.0), (0.0, 1.0), kappa, 1e3, 0.3, 1.0, spring_in_stiffness=False)
    two_contact = CoupledModel(
        two.mass_kg, two.damping_N_s_per_m, two.stiffness_N_per_m,
        two.delayed_stiffness_N_per_m + 0.3 * kappa * np.outer([0.0, 1.0], [1.0, 0.0]),
    )  # fmt: skip
    ten = hidden(10, 10)
    cm, km, dm = (np.ascontiguousarray(m) for m in ten._per_mass)
    runs = {}
    for scheme, history in (("rk4", "hermite"), ("rk6", "quintic")):
        runs[f"one-mode engine, {scheme}"] = lambda s=scheme, h=history: simulate(
            PAPER_MODE, TAU, DURATION, DT, h, pulse, scheme=s
        )
        for label, model, contacts in (
            ("n = 1", paper, ()),
            ("n = 2", two, ()),
            ("n = 2, one contact", two_contact, (contact,)),
            ("n = 4", hidden(4, 4), ()),
            ("n = 10", ten, ()),
        ):
            runs[f"{label}, {scheme}"] = lambda m=model, c=contacts, s=scheme: coupled_simulate(
                m, TAU, DURATION, DT, force, s, contacts=c
            )
        runs[f"n = 10 products only, {scheme}"] = lambda s=scheme: _matvec_bound(
            STEPS, STAGES[s], cm, km, dm, np.zeros(1)
        )
    for fn in runs.values():  # compile and warm
        fn()
    best = dict.fromkeys(runs, math.inf)
    for _ in range(REPEATS):
        for name, fn in runs.items():
            start = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - start)
    rate = {name: STEPS / t for name, t in best.items()}
    rows = []
    for scheme in ("rk4", "rk6"):
        one = rate[f"one-mode engine, {scheme}"]
        bound = rate[f"n = 10 products only, {scheme}"]
        for name in [k for k in rate if k.endswith(scheme)]:
            rows.append(
                (name, rate[name], rate[name] / one, rate[name] / bound if name.startswith("n = 10,") else None)
            )
    machine = f"{cpu_model()}, {platform.python_version()}"
    lines = ["# The engine for n degrees of freedom", "", f"{machine}; 1e6 steps, best of {REPEATS}, interleaved.", ""]
    lines += ["| run | steps/s | / one-mode engine | / products only |", "|---|---:|---:|---:|"]
    for name, r, vs_one, vs_bound in rows:
        lines.append(f"| {name} | {r:.3g} | {vs_one:.2f} | {'' if vs_bound is None else f'{vs_bound:.2f}'} |")
    OUT.mkdir(parents=True, exist_ok=True)
    write_text(OUT / "coupled_engine.md", "\n".join(lines) + "\n")
    write_json(OUT / "coupled_engine.json", {"machine": machine, "steps_per_s": rate, "best_s": best})
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
