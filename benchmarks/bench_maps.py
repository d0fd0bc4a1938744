"""Benchmark: the propensity map's kernel, its shards, its wall time in the pipeline, and how its cost grows.

1. Kernel rate: the default map's unstable cells (its 200 x 200 plan) through simulate_summaries, the batched
   SIMD kernel against the scalar one-run-per-thread kernel it replaced, on one thread and on two,
   interleaved, best of 5; in trajectory-steps per second per core (steps the runs needed, not lane-steps).
2. History loads: the batched step loop with every lane at one delay (contiguous loads, the kernel's path
   while a batch's lanes share a delay) against sixteen different delays (per-lane loads), best of 5.
3. Balance: the default plan's four shards (dealt by run length) timed one by one on one thread, against
   four contiguous ranges of cells, as the pipeline used to split them.
4. The default map (rules map_plan, map_shard, map_gather) in a scratch copy by Snakemake on 1 and 2 cores,
   with the numba cache warm and cold (compilation included), best of 3.
5. Cost against cells, 40^2 .. 400^2 (the default map's axes, finer or coarser), two threads.
Writes results/benchmarks/maps.{json,md} and maps.png.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import matplotlib.pyplot as plt  # noqa: E402
from bench_charts import cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.mode import PAPER_MODE  # noqa: E402
from squeal_delay.pipeline.specs import default_specs
from squeal_delay.plotting.style import STYLE, save_figure
from squeal_delay.simulation import batched  # noqa: E402
from squeal_delay.simulation.maps import map_cells, map_plan, shard_range, simulate_plan

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "benchmarks"
DEFAULTS = default_specs()  # the schema's defaults: the paper's set-up and the pipeline's assumptions
PULSE = DEFAULTS.simulation.excitation
CONTACT = DEFAULTS.simulation.contact.contact
MAP = DEFAULTS.maps.map


def timed(fn):
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def kernel_rates(plan, repeats=5):
    """Best-of-``repeats`` seconds of the plan's runs per kernel and thread count, interleaved."""
    runs = {k: v[plan["max_duration_s"] > 0] for k, v in plan.items()}
    cases = [("batched", 1), ("scalar", 1), ("batched", 2), ("scalar", 2)]
    best = {case: np.inf for case in cases}
    steps = None
    for _ in range(repeats):
        for kernel, threads in cases:
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
            seconds, out = timed(lambda k=kernel: simulate_plan(MAP, PAPER_MODE, CONTACT, PULSE, runs, kernel=k))
            best[(kernel, threads)] = min(best[(kernel, threads)], seconds)
            steps = float(np.sum(np.round(out["t_end_s"] / MAP.dt_s)))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return steps, best


def history_loads(repeats=5):
    """Lane-steps per second of the batched step loop, all lanes at one delay against sixteen delays."""
    L = batched.LANES
    rng = np.random.default_rng(0)

    def rate(offsets, shared):
        S = np.zeros(batched._ROWS * L)

        def row(k, value):
            S[k * L : (k + 1) * L] = value

        row(batched._ALIVE, 1.0)
        row(batched._MAXSTEPS, 1e12)
        row(batched._BOUND, 1e300)
        row(batched._WN2, (2 * np.pi * 1500.0) ** 2)
        row(batched._TWO_N, 2 * 0.005 * 2 * np.pi * 1500.0)
        row(batched._KN, 3e7)
        row(batched._FLOOR, -150.0)
        row(batched._AMP, 100.0)
        for k in range(4):
            row(batched._WM + k, 0.25)
            row(batched._WE + k, 0.25)
        ring = np.zeros(2 * 128 * L)
        J = np.concatenate([offsets, offsets + 1, offsets + 2]).astype(np.int64)
        batched._step_window(0, 10, 1e-5, 0.0, 1e-4, 127, S, J, ring, shared)
        steps, best = 200_000, np.inf
        for _ in range(repeats):
            seconds, _ = timed(lambda: batched._step_window(0, steps, 1e-5, 0.0, 1e-4, 127, S, J, ring, shared))
            best = min(best, seconds)
        return steps * L / best

    shared = np.full(L, -60)
    mixed = -rng.integers(1, 120, L)
    out = {"shared_delay": [], "sixteen_delays": []}
    for _ in range(2):  # interleaved
        out["shared_delay"].append(rate(shared, True))
        out["sixteen_delays"].append(rate(mixed, False))
    return {k: max(v) for k, v in out.items()}


def shard_walls(plan, shards=4, repeats=5):
    """Best-of-``repeats`` seconds per shard on one thread, and its RK4 steps: dealt by run length (the plan's
    shards) and as contiguous ranges of cells, interleaved."""
    numba.set_num_threads(1)
    parts = {
        "dealt_by_run_length": [plan["shard"] == s for s in range(shards)],
        "contiguous_ranges": [np.isin(plan["cell"], list(shard_range(MAP, s, shards))) for s in range(shards)],
    }
    seconds = {k: [np.inf] * shards for k in parts}
    steps = {k: [0.0] * shards for k in parts}
    for _ in range(repeats):
        for kind, masks in parts.items():
            for s, mine in enumerate(masks):
                rows = {k: v[mine] for k, v in plan.items()}
                took, out = timed(lambda rows=rows: simulate_plan(MAP, PAPER_MODE, CONTACT, PULSE, rows))
                seconds[kind][s] = min(seconds[kind][s], took)
                steps[kind][s] = float(np.sum(np.round(out["t_end_s"][out["max_duration_s"] > 0] / MAP.dt_s)))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return seconds, steps


def pipeline_walls(repeats=3):
    """Best wall time of `snakemake map_gather` from no results, per (cores, numba cache) in a scratch copy."""
    walls = {}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp) / "copy"
        work.mkdir()
        for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs"):
            src = ROOT / name
            (shutil.copytree if src.is_dir() else shutil.copy2)(src, work / name)
        for _ in range(repeats):
            for cores in (1, 2):
                for cache in ("warm", "cold"):
                    shutil.rmtree(work / "results", ignore_errors=True)
                    shutil.rmtree(work / ".snakemake", ignore_errors=True)
                    env = dict(os.environ)
                    if cache == "cold":
                        env["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(dir=tmp)
                    seconds, _ = timed(
                        lambda env=env, cores=cores: subprocess.run(
                            [str(Path(sys.executable).parent / "snakemake"), "map_gather", "--cores", str(cores)],
                            cwd=work,
                            env=env,
                            check=True,
                            capture_output=True,
                        )
                    )
                    key = f"{cores} core(s), numba cache {cache}"
                    walls[key] = min(walls.get(key, np.inf), seconds)
    return walls


def main() -> int:
    plan = map_plan(MAP, PAPER_MODE, CONTACT, PULSE, 4)
    map_cells(MAP, PAPER_MODE, CONTACT, PULSE, range(40))  # compile or load the kernels
    steps, best = kernel_rates(plan)
    rates = {f"{k} kernel, {t} thread(s)": steps / s / t for (k, t), s in best.items()}
    loads = history_loads()
    shard_seconds, shard_steps = shard_walls(plan)
    dealt, ranged = shard_seconds["dealt_by_run_length"], shard_seconds["contiguous_ranges"]
    walls = pipeline_walls()

    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    growth = []
    for side in (40, 80, 200, 400):
        spec = replace(MAP, points=side, tau_points=side)
        seconds = min(
            timed(lambda s=spec, n=side * side: map_cells(s, PAPER_MODE, CONTACT, PULSE, range(n)))[0] for _ in range(2)
        )
        growth.append({"cells": side * side, "seconds": seconds})

    result = {
        "machine": {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]},
        "default_map_runs": {"cells": int(np.sum(plan["max_duration_s"] > 0)), "steps": steps},
        "kernel_seconds": {f"{k} kernel, {t} thread(s)": s for (k, t), s in best.items()},
        "steps_per_s_per_core": rates,
        "lane_steps_per_s": loads,
        "shard_seconds_one_thread": shard_seconds,
        "shard_steps": shard_steps,
        "default_map_wall_s": walls,
        "cost_vs_cells": growth,
    }
    write_json(OUT / "maps.json", result)

    def spread(times):
        mean = np.mean(times)
        return max(abs(t - mean) for t in times) / mean

    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.4))
        cells = np.array([g["cells"] for g in growth])
        seconds = np.array([g["seconds"] for g in growth])
        a.loglog(cells, seconds, "o-", label="map_cells, 2 threads")
        a.loglog(cells, seconds[-1] * cells / cells[-1], ":", color="0.5", label="linear")
        a.set_xlabel("cells")
        a.set_ylabel("time (s)")
        a.legend()
        x = np.arange(4)
        b.bar(x - 0.2, dealt, 0.4, label="dealt by run length")
        b.bar(x + 0.2, ranged, 0.4, label="contiguous cells")
        b.set_xticks(x)
        b.set_xlabel("shard of the default map")
        b.set_ylabel("time (s), one thread")
        b.legend()
        fig.suptitle("Propensity map cost")
        fig.tight_layout()
    save_figure(fig, OUT / "maps.png")
    lines = [
        "# Propensity map benchmark",
        "",
        "Machine: {processor}, {cpus} CPUs, Python {python}".format(**result["machine"]),
        "",
        f"Default map: {result['default_map_runs']['cells']} unstable cells, {steps:.4g} RK4 steps to settle or stop.",
        "",
        "| kernel | threads | time (s) | steps/s per core |",
        "|---|---|---|---|",
        *(f"| {k} | {t} | {s:.3f} | {steps / s / t:.3g} |" for (k, t), s in best.items()),
        "",
        f"Batched step loop: {loads['shared_delay']:.3g} lane-steps/s with one delay in all lanes (contiguous "
        f"history loads), {loads['sixteen_delays']:.3g} with sixteen delays (gathered loads).",
        "",
        "Shards on one thread (s): dealt by run length "
        + ", ".join(f"{t:.2f}" for t in dealt)
        + f" (largest deviation from the mean {spread(dealt):.1%}); contiguous cells "
        + ", ".join(f"{t:.2f}" for t in ranged)
        + f" ({spread(ranged):.1%}). Their RK4 steps deviate from the mean by at most "
        + f"{spread(shard_steps['dealt_by_run_length']):.1%} (dealt) and {spread(shard_steps['contiguous_ranges']):.1%}"
        + " (contiguous).",
        "",
        "Default map (200 x 200) through Snakemake, wall time (best of 3): "
        + ", ".join(f"{k} {v:.1f} s" for k, v in walls.items())
        + ".",
        "",
        "Cost against cells (2 threads): " + ", ".join(f"{g['cells']}: {g['seconds']:.2f} s" for g in growth) + ".",
    ]
    write_text(OUT / "maps.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
