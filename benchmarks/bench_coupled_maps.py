"""Benchmark: the coupled maps' batched kernel (squeal_delay.simulation.coupled_batched) against the single-run engine.

Runs: 64 cells of the bundled Hoffmann model with its belt contact (friction coefficients 0.2 .. 0.35, delays
0.1 .. 0.5 ms), each 0.2 s at dt = 5e-6 s (40,000 steps) from a 100 N pulse, with no bound, so that every run goes
its whole length and each configuration does the same work; best of 5, the configurations interleaved:

- ``coupled_simulate`` cell after cell (the single-run engine, RK4 with Hermite history, dense output);
- the batched kernel's loop worker, on one thread;
- its generated worker (straight-line code per model size), on one thread and on two.

The rate is run-steps per second. Writes results/benchmarks/coupled_maps.{json,md}.
"""

from __future__ import annotations

import dataclasses
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.files import read_model_file  # noqa: E402
from squeal_delay.simulation.coupled import ForcePulse, contact_rows, coupled_simulate  # noqa: E402
from squeal_delay.simulation.coupled_batched import coupled_summaries_batched  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
ROOT = Path(__file__).resolve().parents[1]
DT, DURATION, REPEATS, WINDOW = 5e-6, 0.2, 5, 4000
STEPS = int(round(DURATION / DT))


def cells():
    f = read_model_file(ROOT / "config" / "coupled" / "hoffmann_2dof.yaml")
    out = []
    for mu in np.linspace(0.2, 0.35, 8):
        contacts = tuple(dataclasses.replace(c, friction_coefficient=float(mu)) for c in f.contacts)
        for tau in np.linspace(1e-4, 5e-4, 8):
            out.append((f.friction.at(float(mu)), contacts, float(tau)))
    return out


def batch(items):
    keys = ("cm", "km", "dm", "bvec", "normals", "delayed_dir", "instant_dir", "spring_dir", "u_floor")
    runs = {k: [] for k in keys}
    for model, contacts, _ in items:
        rows, u_floor = contact_rows(model, contacts)
        values = (*model._per_mass, np.linalg.inv(model.mass_kg)[:, 1], rows["normal"], rows["delayed"],
                  rows["instant"], rows["spring"], u_floor)  # fmt: skip
        for key, value in zip(keys, values):
            runs[key].append(value)
    runs = {k: np.array(v) for k, v in runs.items()}
    count = len(items)
    runs.update(max_steps=np.full(count, STEPS), delay_s=np.array([c[2] for c in items]),
                amp=np.full(count, 100.0), bound_m=np.full(count, np.inf))  # fmt: skip
    return runs


def main() -> int:
    items = cells()
    runs = batch(items)
    pulse = ForcePulse(1, 100.0, 0.01, 1e-4)

    def engine():
        for model, contacts, tau in items:
            coupled_simulate(model, tau, DURATION, DT, pulse, contacts=contacts)

    configs = {
        "coupled_simulate, cell after cell": engine,
        "batched, loop worker, 1 thread": lambda: coupled_summaries_batched(
            runs, DT, 0.01, 1e-4, WINDOW, 0.0, threads=1, kernel="loops"
        ),
        "batched, generated worker, 1 thread": lambda: coupled_summaries_batched(
            runs, DT, 0.01, 1e-4, WINDOW, 0.0, threads=1
        ),
        "batched, generated worker, 2 threads": lambda: coupled_summaries_batched(
            runs, DT, 0.01, 1e-4, WINDOW, 0.0, threads=2
        ),
    }
    for fn in configs.values():  # compile and warm
        fn()
    best = dict.fromkeys(configs, math.inf)
    for _ in range(REPEATS):
        for name, fn in configs.items():
            start = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - start)
    work = len(items) * STEPS
    rate = {name: work / t for name, t in best.items()}
    single = rate["coupled_simulate, cell after cell"]
    machine = f"{cpu_model()}, {platform.python_version()}"
    lines = ["# The coupled maps' batched kernel", "",
             f"{machine}; {len(items)} Hoffmann cells of {STEPS} steps, best of {REPEATS}, interleaved.", "",
             "| run | run-steps/s | / single-run engine |", "|---|---:|---:|"]  # fmt: skip
    for name, r in rate.items():
        lines.append(f"| {name} | {r:.3g} | {r / single:.2f} |")
    OUT.mkdir(parents=True, exist_ok=True)
    write_text(OUT / "coupled_maps.md", "\n".join(lines) + "\n")
    write_json(OUT / "coupled_maps.json", {"machine": machine, "run_steps_per_s": rate, "best_s": best})
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
