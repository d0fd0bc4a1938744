"""Benchmark: the exact crossing table of a coupled model (``analyse_coupled``) against its size.

The exact method's companion matrix is 4 n^2 square, so its cost grows like n^6. For n = 2 to 20 a
model of kHz modes with one delayed friction contact (rank-1 D) is analysed for tau up to 3 ms, best of 5; beside
it, for n <= 8, one count of unstable roots by the collocation (the second method) at tau = 1.5 ms. Writes
results/benchmarks/coupled.{json,md}.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.coupled import CoupledModel  # noqa: E402
from squeal_delay.stability.coupled import analyse_coupled  # noqa: E402
from squeal_delay.stability.coupled_spectrum import coupled_unstable_count  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"


def brake_model(n: int, seed: int = 0) -> CoupledModel:
    """Modes from 0.5 to 5 kHz in modal coordinates (M = I), 1 % damping, one pad contact: D = mu k_c t n^T."""
    rng = np.random.default_rng(seed)
    wn = 2 * np.pi * np.linspace(500.0, 5000.0, n)
    normal, tangential = rng.standard_normal(n), rng.standard_normal(n)
    delayed = 0.05 * np.mean(wn**2) * np.outer(tangential, normal) / n
    return CoupledModel(np.eye(n), np.diag(0.02 * wn), np.diag(wn**2), delayed)


def main() -> int:
    rows = []
    for n in (2, 4, 6, 8, 10, 12, 16, 20):
        model = brake_model(n)
        repeats = 5 if n <= 12 else 1
        exact = best_time(lambda m=model: analyse_coupled(m, 0.003), repeats, warm_up=True)
        crossings = len(analyse_coupled(model, 0.003).crossings)
        colloc = best_time(lambda m=model: coupled_unstable_count(m, 0.0015), 3) if n <= 8 else None
        rows.append({"dof": n, "exact_s": exact, "crossings": crossings, "collocation_count_s": colloc})
        shown = f"{colloc * 1e3:.1f} ms" if colloc is not None else "not timed"
        print(f"n = {n:2d}: exact table {exact * 1e3:.1f} ms ({crossings} crossings); one collocation count {shown}")
    result = {"machine": cpu_model(), "tau_max_s": 0.003, "rows": rows}
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "coupled.json", result)
    lines = [
        f"# Coupled-mode exact stability ({cpu_model()})",
        "",
        "| n | exact table | crossings | one collocation count |",
        "|---:|---:|---:|---:|",
    ]
    lines += [
        f"| {r['dof']} | {r['exact_s'] * 1e3:.1f} ms | {r['crossings']} | "
        + (f"{r['collocation_count_s'] * 1e3:.1f} ms |" if r["collocation_count_s"] is not None else "- |")
        for r in rows
    ]
    write_text(OUT / "coupled.md", "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
