"""Benchmark: the crossing table of a coupled model (``analyse_coupled``) against its size, by both routes.

The exact route's companion matrix is 4 n^2 square, so its cost grows like n^6; the sweep route solves an n x n
pencil at some thousands of frequencies, so it grows like n^3 (n^4 with the points it adds per mode). For n = 2 to
50 a model of kHz modes with one delayed friction contact (rank-1 D, as tests/stability/test_coupled.py makes
them) is analysed for tau up to 3 ms by each route it admits, best of 3 (1 past n = 20), and the two tables are
compared; beside them, for n <= 8, one count of unstable roots by the collocation (the second method). Writes
results/benchmarks/coupled.{json,md}: the switch-over size of ``EXACT_ROUTE_DOF`` comes from here.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.coupled import CoupledModel  # noqa: E402
from squeal_delay.stability.coupled import MAX_EXACT_DOF, analyse_coupled  # noqa: E402
from squeal_delay.stability.coupled_spectrum import coupled_unstable_count  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"


def brake_model(n: int, seed: int = 0) -> CoupledModel:
    """Modes from 0.5 to 3 kHz, 1 % damping, a mass matrix off the identity and one contact (rank-1 D) strong
    enough to destabilize (the tests' random model)."""
    rng = np.random.default_rng(seed)
    wn = 2 * np.pi * rng.uniform(500, 3000, n)
    q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    a = rng.standard_normal((n, n))
    mass = np.eye(n) + 0.1 * a @ a.T / n
    delayed = 0.3 * np.mean(wn**2) * np.outer(rng.standard_normal(n), rng.standard_normal(n))
    return CoupledModel(mass, q @ np.diag(0.02 * wn) @ q.T, q @ np.diag(wn**2) @ q.T, delayed)


def main() -> int:
    rows = []
    for n in (2, 4, 8, 12, 16, 20, 24, 50):
        model = brake_model(n)
        repeats = 3 if n <= 20 else 1
        exact = (
            best_time(lambda m=model: analyse_coupled(m, 0.003, "exact"), repeats, warm_up=n <= 20)
            if n <= MAX_EXACT_DOF
            else None
        )
        sweep = best_time(lambda m=model: analyse_coupled(m, 0.003, "sweep"), repeats)
        table = analyse_coupled(model, 0.003, "sweep").crossings
        agree = None
        if exact is not None:
            other = analyse_coupled(model, 0.003, "exact").crossings
            agree = len(other) == len(table) and all(
                abs(x.delay_s - y.delay_s) <= 1e-10 * x.delay_s for x, y in zip(other, table)
            )
        colloc = best_time(lambda m=model: coupled_unstable_count(m, 0.0015), 3) if n <= 8 else None
        rows.append(
            {
                "dof": n,
                "exact_s": exact,
                "sweep_s": sweep,
                "crossings": len(table),
                "routes_agree": agree,
                "collocation_count_s": colloc,
            }
        )
        shown = ", ".join(
            f"{name} {value * 1e3:.1f} ms"
            for name, value in (("exact", exact), ("sweep", sweep), ("one collocation count", colloc))
            if value is not None
        )
        print(f"n = {n:2d}: {len(table)} crossings; {shown}" + ("" if agree in (None, True) else " ROUTES DIFFER"))
    result = {"machine": cpu_model(), "tau_max_s": 0.003, "rows": rows}
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "coupled.json", result)
    lines = [
        f"# Coupled-mode exact stability ({cpu_model()})",
        "",
        "| n | crossings | exact route | sweep route | one collocation count |",
        "|---:|---:|---:|---:|---:|",
    ]

    def ms(value):
        return "-" if value is None else f"{value * 1e3:.1f} ms"

    lines += [
        f"| {r['dof']} | {r['crossings']} | {ms(r['exact_s'])} | {ms(r['sweep_s'])} | {ms(r['collocation_count_s'])} |"
        for r in rows
    ]
    write_text(OUT / "coupled.md", "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
