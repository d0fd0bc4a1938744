"""Benchmark: the exact stability chart by the direct method against the spectral root count.

Builds the default 1000 x 1000 (tau, k_n) chart by the vectorized direct method (best of several runs)
and counts, on a random sample of its cells, the unstable roots by collocation + Newton; also times the
three default sweeps, and the chart's cost against its size, 100^2 .. 4000^2 cells, counted in blocks of
2^16 cells and (for comparison) whole. Writes results/benchmarks/charts.{json,md} and charts_scaling.png.
Run with `make bench`.
The work is single-threaded (numpy elementwise code; BLAS limited to one thread below).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.mode import PAPER_MODE, ModeParameters  # noqa: E402
from squeal_delay.stability.sensitivity import SweepSpec, chart_axes, stability_chart, sweep, sweep_values  # noqa: E402
from squeal_delay.stability.spectrum import unstable_root_count  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict:
    """The machine a benchmark ran on: processor, CPUs, Python."""
    return {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]}


def machine_text(m: dict) -> str:
    """:func:`machine` as the line a benchmark's table begins with."""
    return f"Machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}"


def best_time(fn, repeats: int, warm_up: bool = False) -> float:
    """The shortest of ``repeats`` timed calls of ``fn`` (after one untimed call if ``warm_up``)."""
    if warm_up:
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> int:
    axes = chart_axes("coupling", 5e5, 1.2e8, 1000, "log", 0.004, 1000)
    counts = stability_chart(PAPER_MODE, axes)
    direct_s = best_time(lambda: stability_chart(PAPER_MODE, axes), 7)
    cells = counts.size

    rng = np.random.default_rng(1)
    sample = list(zip(rng.integers(0, 1000, 200), rng.integers(0, 1000, 200)))
    agree = 0
    start = time.perf_counter()
    for i, j in sample:
        mode = ModeParameters(1500.0, 0.005, float(axes["values"][i]))
        agree += unstable_root_count(mode, float(axes["delay_s"][j])) == counts[i, j]
    spectral_s = time.perf_counter() - start

    specs = [
        SweepSpec("natural_frequency", 700.0, 3000.0, 2001, "linear"),
        SweepSpec("damping_ratio", 0.0005, 0.25, 2001, "log"),
        SweepSpec("coupling", 5e5, 1.2e8, 2001, "log"),
    ]
    sweep_s = {s.parameter: best_time(lambda s=s: sweep(s.parameter, sweep_values(s), PAPER_MODE), 20) for s in specs}

    from squeal_delay.stability import direct as stability

    scaling = []
    for side in (100, 250, 500, 1000, 2000, 4000):
        grid = chart_axes("coupling", 5e5, 1.2e8, side, "log", 0.004, side)
        row = {"cells": side * side}
        for name, chunk in (("blocks", stability._GRID_CHUNK), ("whole", 1 << 62)):
            saved = stability._GRID_CHUNK
            stability._GRID_CHUNK = chunk
            try:
                row[name] = (
                    side * side / best_time(lambda g=grid: stability_chart(PAPER_MODE, g), 5 if side < 4000 else 3)
                )
            finally:
                stability._GRID_CHUNK = saved
        scaling.append(row)

    result = {
        "machine": {
            "platform": platform.platform(),
            "processor": cpu_model(),
            "cpus": os.cpu_count(),
            "python": sys.version.split()[0],
            "numpy": np.__version__,
        },
        "chart_cells": cells,
        "direct_method_s": direct_s,
        "direct_cells_per_s": cells / direct_s,
        "spectral_sample_cells": len(sample),
        "spectral_s": spectral_s,
        "spectral_cells_per_s": len(sample) / spectral_s,
        "ratio_direct_over_spectral": (cells / direct_s) / (len(sample) / spectral_s),
        "sample_counts_agree": int(agree),
        "sweeps_2001_points_s": sweep_s,
        "cells_per_s_against_size": scaling,
    }
    write_json(OUT / "charts.json", result)
    import matplotlib.pyplot as plt

    from squeal_delay.plotting.style import STYLE, save_figure

    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 3.6))
        cells_axis = [r["cells"] for r in scaling]
        ax.semilogx(cells_axis, [r["blocks"] for r in scaling], "o-", label="in blocks of 2^16 cells (the library)")
        ax.semilogx(cells_axis, [r["whole"] for r in scaling], "s--", label="whole-chart temporaries")
        ax.set_xlabel("chart cells")
        ax.set_ylabel("cells per second")
        ax.set_ylim(bottom=0)
        ax.legend()
        ax.set_title("Exact stability chart: cost per cell against size")
        fig.tight_layout()
    save_figure(fig, OUT / "charts_scaling.png")
    lines = [
        "# Stability chart benchmark",
        "",
        "Machine: {processor}, {cpus} CPUs, {platform}, Python {python}, numpy {numpy}".format(**result["machine"]),
        "",
        "| method | cells | time (s) | cells per second |",
        "|---|---:|---:|---:|",
        f"| direct method, vectorized | {cells} | {direct_s:.4f} | {cells / direct_s:.3g} |",
        f"| collocation + Newton | {len(sample)} | {spectral_s:.3f} | {len(sample) / spectral_s:.3g} |",
        "",
        f"Ratio (direct / spectral, cells per second): {result['ratio_direct_over_spectral']:.3g}. "
        f"Sampled cells where the two counts agree: {agree} of {len(sample)}.",
        "",
        "Sweeps of 2001 points: " + ", ".join(f"{k} {v * 1e3:.2f} ms" for k, v in sweep_s.items()) + ".",
        "",
        "Cells per second against the chart's size (in blocks / whole): "
        + ", ".join(f"{r['cells']}: {r['blocks']:.3g} / {r['whole']:.3g}" for r in scaling)
        + ".",
    ]
    write_text(OUT / "charts.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0 if agree == len(sample) else 1


if __name__ == "__main__":
    sys.exit(main())
