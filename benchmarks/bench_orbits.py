"""Benchmark: squeal limit cycles as periodic orbits (squeal_delay.orbits) against finding them by simulation.

Issue 13 asks for one orbit in under 50 ms, a 200-point branch with multipliers in under 10 s and the band
edges of a 200-value k_n axis in under a minute, compared with finding the same cycle by simulation until
settled. Measured here, best of 5 (the axis: best of 3), interleaved where two methods are compared:

* one orbit at the paper's point (tau = 0.3 ms, N0 = 50 N) by ``periodic_orbit``;
* the same cycle by the engine from rest until it settles, at the step that reaches the orbit's accuracy
  (``simulate_summaries``, four 5 ms windows agreeing to the given tolerance), at tolerances 1e-3..1e-6: the
  simulation's accuracy-time front, each point's error measured against the orbit;
* a 200-point branch in k_n at tau = 0.3 ms, and in tau over the first lobe, multipliers at every point;
* the band edges over the default map's 200 k_n values (``band_edges_over_coupling``);
* the convergence of the collocation: the error of 1/amplitude against the number of mesh intervals, with the
  switching times' images on the mesh (levels 3 and 1) and without (a uniform mesh).

Writes results/benchmarks/orbits.{json,md} and orbits_convergence.png.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.model.mode import PAPER_MODE, ModeArrays  # noqa: E402
from squeal_delay.orbits.bands import band_edges_over_coupling, branch_rows  # noqa: E402
from squeal_delay.orbits.collocation import DEGREE, _solve  # noqa: E402
from squeal_delay.orbits.continuation import coupling_branches, orbit_branches  # noqa: E402
from squeal_delay.orbits.guesses import _df_guesses, _start  # noqa: E402
from squeal_delay.orbits.orbit import periodic_orbit  # noqa: E402
from squeal_delay.orbits.points import _Scale  # noqa: E402
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.simulate import simulate_summaries

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
CONTACT = ContactSeparation(50.0, 0.3, 0.1)
PULSE = Excitation(100.0, 0.01, 1e-4)
DELAY = 0.0003
NEAR_EDGE = 0.00031  # 0.4 us inside the band's edge: the largest multiplier is 0.998, the attraction slow


def simulate_until_settled(dt_s: float, tol: float, delay_s: float = DELAY):
    floor = CONTACT.friction_coefficient * CONTACT.normal_force_N / CONTACT.modal_mass_kg
    return simulate_summaries(
        ModeArrays.of(PAPER_MODE),
        np.array([-floor]),
        np.array([delay_s]),
        np.array([20.0]),
        dt_s,
        PULSE,
        np.array([1e6 * floor / PAPER_MODE.coupling_per_s2]),
        0.005,
        tol,
    )


def convergence() -> list[dict]:
    scale = _Scale.of(PAPER_MODE, CONTACT)
    ((period, eps),) = _df_guesses(scale.zeta, scale.k, scale.omega_n * DELAY)

    def solved(n, levels, degree=DEGREE):
        start = _start(period, eps, scale.omega_n * DELAY, scale.k, n, degree)
        return _solve(start, scale.zeta, ("period", "eps"), levels=levels, intervals=n).eps

    ref = solved(64, 3, 8)
    rows = []
    for n in (4, 6, 8, 12, 16, 24, 32, 48, 64):
        rows.append({"intervals": n, **{f"levels_{lv}": abs(solved(n, lv) / ref - 1) for lv in (0, 1, 3)}})
    return rows


def plot_convergence(rows, path):
    import matplotlib.pyplot as plt

    from squeal_delay.plotting.style import STYLE, save_figure

    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        n = [r["intervals"] for r in rows]
        for key, label in (
            ("levels_3", "switching times + 3 images on the mesh (default)"),
            ("levels_1", "switching times + 1 image"),
            ("levels_0", "uniform mesh (kinks inside intervals)"),
        ):
            ax.loglog(n, [max(r[key], 1e-16) for r in rows], "o-", label=label)
        ax.set_xlabel("mesh intervals per period (degree 6)")
        ax.set_ylabel("relative error of the amplitude")
        ax.legend(fontsize=7)
        ax.set_title("Collocation of the squeal limit cycle: convergence", fontsize=9)
        fig.tight_layout()
    save_figure(fig, path)


def main() -> int:
    from squeal_delay.simulation.simulate import STATUS

    orbit = periodic_orbit(PAPER_MODE, DELAY, CONTACT)
    one_orbit_s = best_time(lambda: periodic_orbit(PAPER_MODE, DELAY, CONTACT), 5, warm_up=True)
    sims = []
    for delay in (DELAY, NEAR_EDGE):
        o = periodic_orbit(PAPER_MODE, delay, CONTACT).point
        orbit_s = best_time(lambda d=delay: periodic_orbit(PAPER_MODE, d, CONTACT), 5, warm_up=True)
        amp = max(o.x_max_m, -o.x_min_m)
        for dt, tol in ((1e-5, 1e-3), (1e-5, 1e-4), (2e-6, 1e-5), (1e-6, 1e-6)):
            simulate_until_settled(dt, tol, delay)  # compile and warm up
            t = best_time(lambda d=dt, q=tol, x=delay: simulate_until_settled(d, q, x), 5)
            r = simulate_until_settled(dt, tol, delay)
            sims.append(
                {
                    "delay_s": delay,
                    "floquet_max_abs": o.floquet_max_abs,
                    "orbit_time_s": orbit_s,
                    "dt_s": dt,
                    "tol": tol,
                    "time_s": t,
                    "status": STATUS[int(r["status"][0])],
                    "simulated_s": float(r["t_end_s"][0]),
                    "amplitude_rel_error": abs(float(r["amplitude_m"][0]) / amp - 1),
                    "freq_rel_error": abs(float(r["freq_hz"][0]) / o.freq_hz - 1),
                }
            )
    (kn_branch,) = coupling_branches(PAPER_MODE, CONTACT, DELAY, 5e5, 1.2e8)

    def branch_kn():
        (b,) = coupling_branches(PAPER_MODE, CONTACT, DELAY, 5e5, 1.2e8)
        return branch_rows([b], PAPER_MODE, CONTACT, 200)

    def branch_tau():
        bs = orbit_branches(PAPER_MODE, CONTACT, 0.00028, 0.00032)
        return branch_rows(bs, PAPER_MODE, CONTACT, 200)

    kn_rows, tau_rows = branch_kn(), branch_tau()
    branch_kn_s = best_time(branch_kn, 5)
    branch_tau_s = best_time(branch_tau, 5)
    couplings = np.geomspace(5e5, 1.2e8, 200)
    axis_s = best_time(lambda: band_edges_over_coupling(PAPER_MODE, CONTACT, couplings, 1e-5, 0.0012), 3)
    conv = convergence()
    OUT.mkdir(parents=True, exist_ok=True)
    plot_convergence(conv, OUT / "orbits_convergence.png")
    result = {
        "machine": {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]},
        "one_orbit": {
            "time_s": one_orbit_s,
            "x_max_m": orbit.point.x_max_m,
            "freq_hz": orbit.point.freq_hz,
            "trivial_multiplier_error": orbit.point.trivial_multiplier_error,
        },
        "simulation_until_settled": sims,
        "branch_200_points_coupling": {"time_s": branch_kn_s, "orbits": len(kn_rows)},
        "branch_200_points_delay": {"time_s": branch_tau_s, "orbits": len(tau_rows)},
        "band_edges_200_couplings": {"time_s": axis_s},
        "convergence": conv,
        "kn_branch_points": len(kn_branch.points),
    }
    write_json(OUT / "orbits.json", result)
    m = result["machine"]
    lines = [
        "# Periodic-orbit benchmark (squeal_delay.orbits)",
        "",
        f"Machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}; best of 5 (the k_n axis: of 3)",
        "",
        "| task | time (s) |",
        "|---|---:|",
        f"| one orbit with its multipliers (paper point, tau = 0.3 ms) | {one_orbit_s:.4f} |",
        f"| 200-point branch in k_n, multipliers at every point | {branch_kn_s:.2f} |",
        f"| 200-point branch in tau (first lobe) | {branch_tau_s:.2f} |",
        f"| band edges of a 200-value k_n axis (0.01-1.2 ms) | {axis_s:.1f} |",
        "",
        "The same cycle by simulation from rest until four 5 ms windows agree to `tol` (the map's engine):",
        "",
        "| tau (s) | largest multiplier | dt (s) | tol | time (s) | ended | simulated (s) | amplitude error "
        "| frequency error | simulation / orbit time |",
        "|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|",
    ]
    lines += [
        f"| {r['delay_s']:g} | {r['floquet_max_abs']:.4f} | {r['dt_s']:g} | {r['tol']:g} | {r['time_s']:.4f} "
        f"| {r['status']} | {r['simulated_s']:.3f} | {r['amplitude_rel_error']:.1e} | {r['freq_rel_error']:.1e} "
        f"| {r['time_s'] / r['orbit_time_s']:.3g} |"
        for r in sims
    ]
    lines += [
        "",
        f"The orbit: x_max = {orbit.point.x_max_m:.8g} m, {orbit.point.freq_hz:.9g} Hz, trivial multiplier off 1 by "
        f"{orbit.point.trivial_multiplier_error:.1e}.",
        "",
        "Convergence (relative error of the amplitude against the 64-interval, degree-8 solution):",
        "",
        "| intervals | located, 3 images | located, 1 image | uniform mesh |",
        "|---:|---:|---:|---:|",
    ]
    lines += [f"| {r['intervals']} | {r['levels_3']:.1e} | {r['levels_1']:.1e} | {r['levels_0']:.1e} |" for r in conv]
    write_text(OUT / "orbits.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
