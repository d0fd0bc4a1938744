"""Benchmark: propensity-map cells per second, ensemble call against one-by-one runs, and the map's wall time.

1. Cells per second on one core: the same 400 unstable cells of the default map, all in one
   simulate_summaries call, and one by one (a simulate_summaries call per cell, and the full engine).
2. The wall time of the default map (rule map_gather) in a scratch copy at 1 and 2 cores (Snakemake jobs;
   one numba thread per shard job).
3. How the cost grows: map_cells time against the number of cells and against the longest run length.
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

from bench_charts import cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.maps import map_cells  # noqa: E402
from squeal_delay.model import PAPER_MODE, ModeArrays  # noqa: E402
from squeal_delay.plotting import STYLE, plt, save_figure  # noqa: E402
from squeal_delay.simulate import simulate_summaries  # noqa: E402
from squeal_delay.specs import default_specs  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "benchmarks"
DEFAULTS = default_specs()  # the schema's defaults: the paper's set-up and the pipeline's assumptions
PULSE = DEFAULTS.simulation.excitation
CONTACT = DEFAULTS.simulation.contact.contact
MAP = DEFAULTS.maps.map


def unstable_cells(count: int):
    spec = replace(MAP, points=40, tau_points=40)
    out = map_cells(spec, PAPER_MODE, CONTACT, PULSE, range(0))  # warm-up compile on no cells
    out = map_cells(spec, PAPER_MODE, CONTACT, PULSE, range(1600))
    pick = np.nonzero(out["unstable_roots"] > 0)[0][:count]
    return {k: v[pick] for k, v in out.items()}


def main() -> int:
    numba.set_num_threads(1)
    cells = unstable_cells(400)
    n = len(cells["delay_s"])
    kn = cells["parameter_value"]
    modes = ModeArrays.from_parameters(PAPER_MODE.natural_frequency_hz, PAPER_MODE.damping_ratio, kn)
    floor = np.full(n, CONTACT.friction_floor_m_s2)
    bound = 100 * CONTACT.normal_force_N / (kn * CONTACT.modal_mass_kg / CONTACT.friction_coefficient)
    arrays = (floor, cells["delay_s"], cells["max_duration_s"])

    def run(index):
        return simulate_summaries(modes[index], *(a[index] for a in arrays), 1e-5, PULSE, bound[index])

    run(slice(0, 2))  # compile
    start = time.perf_counter()
    run(slice(None))
    ensemble_s = time.perf_counter() - start
    start = time.perf_counter()
    for i in range(n):
        run(slice(i, i + 1))
    single_s = time.perf_counter() - start

    growth = []
    for side in (10, 20, 40, 80):
        spec = replace(MAP, points=side, tau_points=side)
        start = time.perf_counter()
        map_cells(spec, PAPER_MODE, CONTACT, PULSE, range(side * side))
        growth.append({"cells": side * side, "seconds": time.perf_counter() - start})
    lengths = []
    for longest in (0.5, 1.0, 2.0, 4.0):
        spec = replace(MAP, points=40, tau_points=40, max_duration_s=longest)
        start = time.perf_counter()
        map_cells(spec, PAPER_MODE, CONTACT, PULSE, range(1600))
        lengths.append({"max_duration_s": longest, "seconds": time.perf_counter() - start})

    walls = {}
    with tempfile.TemporaryDirectory() as tmp:
        for cores in (1, 2):
            work = Path(tmp) / f"c{cores}"
            work.mkdir()
            for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs"):
                src = ROOT / name
                (shutil.copytree if src.is_dir() else shutil.copy2)(src, work / name)
            start = time.perf_counter()
            subprocess.run(
                [str(Path(sys.executable).parent / "snakemake"), "map_gather", "--cores", str(cores), "--quiet"],
                cwd=work,
                check=True,
                capture_output=True,
            )
            walls[cores] = time.perf_counter() - start

    result = {
        "machine": {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]},
        "cells_per_s_one_core": {
            "ensemble": n / ensemble_s,
            "one_by_one": n / single_s,
            "ratio": single_s / ensemble_s,
            "cells": n,
        },
        "default_map_wall_s": {str(k): v for k, v in walls.items()},
        "cost_vs_cells": growth,
        "cost_vs_max_duration": lengths,
    }
    write_json(OUT / "maps.json", result)
    with plt.rc_context(STYLE):
        fig, (a, b) = plt.subplots(1, 2, figsize=(8.0, 3.4))
        a.loglog([g["cells"] for g in growth], [g["seconds"] for g in growth], "o-")
        a.set_xlabel("cells")
        a.set_ylabel("time (s), 2 threads")
        b.plot([g["max_duration_s"] for g in lengths], [g["seconds"] for g in lengths], "o-")
        b.set_xlabel("longest run (s)")
        b.set_ylabel("time (s), 40 x 40 map")
        fig.suptitle("Propensity map cost")
        fig.tight_layout()
    save_figure(fig, OUT / "maps.png")
    c = result["cells_per_s_one_core"]
    lines = [
        "# Propensity map benchmark",
        "",
        "Machine: {processor}, {cpus} CPUs, Python {python}".format(**result["machine"]),
        "",
        f"One core, {n} unstable cells: ensemble {c['ensemble']:.1f} cells/s, one by one {c['one_by_one']:.1f} "
        f"cells/s ({c['ratio']:.2f}x).",
        "Default map (200 x 200) wall time: " + ", ".join(f"{k} core(s) {v:.1f} s" for k, v in walls.items()) + ".",
        "Cost against cells: " + ", ".join(f"{g['cells']}: {g['seconds']:.2f} s" for g in growth) + ".",
        "Cost against the longest run: "
        + ", ".join(f"{g['max_duration_s']} s: {g['seconds']:.2f} s" for g in lengths)
        + ".",
    ]
    write_text(OUT / "maps.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
