"""Propensity maps: the summary runs, the growth rates, the describing function, shards and their join."""

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import quad

from squeal_delay.io import write_columns
from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters
from squeal_delay.orbits.maps import map_orbit_cells, orbit_map_summary
from squeal_delay.pipeline.specs import default_specs
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.maps import (
    deal_by_cost,
    describing_function,
    gather_shards,
    map_axes,
    map_cells,
    map_plan,
    orbit_shard_cells,
    rightmost_growth_rates,
    shard_range,
    simulate_plan,
)
from squeal_delay.simulation.simulate import simulate, simulate_summaries
from squeal_delay.stability.spectrum import rightmost_roots

PULSE = Excitation(100.0, 0.01, 1e-4)
CONTACT = ContactSeparation(50.0, 0.3, 0.1)
DEFAULT_MAP = default_specs().maps.map  # the schema's defaults
SMALL = replace(DEFAULT_MAP, points=12, tau_points=15, tau_max_s=0.0011, max_duration_s=1.5)


def test_describing_function_against_a_numerical_fourier_coefficient():
    kn, floor = 3e7, -150.0
    c = -floor / kn
    for amplitude in (0.5 * c, c, 1.5 * c, 4 * c, 100 * c):

        def g(th, a=amplitude):
            return max(kn * a * np.sin(th), floor) * np.sin(th)

        numeric = quad(g, 0, 2 * np.pi, points=[np.pi, 2 * np.pi], limit=200)[0] / (np.pi * amplitude)
        assert describing_function(amplitude, kn, floor) == pytest.approx(numeric, rel=1e-8)
    assert describing_function(1e9 * c, kn, floor) == pytest.approx(kn / 2, rel=1e-6)


def test_growth_rates_equal_the_spectral_rightmost_root():
    values, delays = map_axes(SMALL)
    sigma = rightmost_growth_rates(ModeArrays.from_parameters(1500.0, 0.005, values), delays)
    checked = 0
    for i in range(len(values)):
        for j in range(0, len(delays), 3):
            if np.isfinite(sigma[i, j]):
                ref = rightmost_roots(ModeParameters(1500.0, 0.005, float(values[i])), float(delays[j]), 1)[0].real
                assert sigma[i, j] == pytest.approx(ref, rel=1e-8, abs=1e-6)
                checked += 1
    assert checked > 20


def test_summary_run_agrees_with_the_full_engine():
    mode = PAPER_MODE
    r = simulate_summaries(
        ModeArrays.of(mode),
        [CONTACT.friction_floor_m_s2],
        [0.0003],
        [1.0],
        1e-5,
        PULSE,
        [5e-4],
    )
    full = simulate(mode, 0.0003, 0.5, dt_s=1e-5, history="hermite", excitation=PULSE, contact=CONTACT)
    late = full.t_s > 0.45
    assert r["status"][0] == 1  # bounded
    assert r["amplitude_m"][0] == pytest.approx(np.abs(full.x_m[late]).max(), rel=2e-3)
    assert r["asymmetry"][0] == pytest.approx(full.x_m[late].max() / -full.x_m[late].min(), rel=2e-3)
    zc = np.nonzero((full.x_m[late][:-1] < 0) & (full.x_m[late][1:] >= 0))[0]
    assert r["freq_hz"][0] == pytest.approx((len(zc) - 1) / ((zc[-1] - zc[0]) * 1e-5), rel=1e-3)


def test_cells_the_exact_chart_calls_stable_decay():
    out = map_cells(SMALL, PAPER_MODE, CONTACT, PULSE, range(SMALL.points * SMALL.tau_points))
    stable = np.nonzero(out["unstable_roots"] == 0)[0][::4]
    r = simulate_summaries(
        ModeArrays.from_parameters(1500.0, 0.005, out["parameter_value"][stable]),
        np.full(len(stable), CONTACT.friction_floor_m_s2),
        out["delay_s"][stable],
        np.full(len(stable), 1.5),
        1e-5,
        PULSE,
        np.full(len(stable), 1.0),
    )
    assert len(stable) > 5
    for k in np.nonzero(r["status"] != 3)[0]:  # slow decay near a boundary: check the trend on the full engine
        mode = ModeParameters(1500.0, 0.005, float(out["parameter_value"][stable[k]]))
        run = simulate(
            mode, float(out["delay_s"][stable[k]]), 1.5, dt_s=1e-5, history="hermite", excitation=PULSE, contact=CONTACT
        )
        early = np.abs(run.x_m[(run.t_s > 0.1) & (run.t_s < 0.2)]).max()
        late = np.abs(run.x_m[run.t_s > 1.4]).max()
        assert late < early, (mode, out["delay_s"][stable[k]])


def test_unstable_cells_end_bounded_unbounded_or_flagged():
    out = map_cells(SMALL, PAPER_MODE, CONTACT, PULSE, range(SMALL.points * SMALL.tau_points))
    unstable = out["unstable_roots"] > 0
    assert set(out["status"][unstable]) <= {"bounded", "unbounded", "not settled"}
    assert set(out["status"][~unstable]) == {"not simulated"}
    # where the half-coupling model is still unstable, separation never bounds the vibration
    assert not np.any((out["predicted"] == "unbounded") & (out["status"] == "bounded"))


@pytest.mark.slow
def test_the_joined_map_does_not_depend_on_the_shard_count(tmp_path):
    """Shards dealt by run length (the pipeline's map_plan and map_shard) or contiguous ranges: one map."""
    whole = map_cells(SMALL, PAPER_MODE, CONTACT, PULSE, range(SMALL.points * SMALL.tau_points))
    for shards in (1, 3, 7):
        plan = map_plan(SMALL, PAPER_MODE, CONTACT, PULSE, shards)
        paths, ranged = [], []
        for s in range(shards):
            mine = plan["shard"] == s
            path = tmp_path / f"{shards}_{s}.parquet"
            write_columns(path, simulate_plan(SMALL, PAPER_MODE, CONTACT, PULSE, {k: v[mine] for k, v in plan.items()}))
            paths.append(path)
            path = tmp_path / f"{shards}_{s}_range.parquet"
            write_columns(path, map_cells(SMALL, PAPER_MODE, CONTACT, PULSE, shard_range(SMALL, s, shards)))
            ranged.append(path)
        for joined in (gather_shards(paths), gather_shards(ranged)):
            assert list(joined) == list(whole)
            for key in whole:
                np.testing.assert_array_equal(joined[key], whole[key])


@pytest.mark.slow
def test_shards_dealt_by_cost_are_balanced():
    rng = np.random.default_rng(1)
    cost = np.concatenate([rng.lognormal(0.0, 1.5, 5000), np.zeros(3000)])
    for shards in (2, 4, 7):
        dealt = deal_by_cost(cost, shards)
        loads = np.bincount(dealt, weights=cost, minlength=shards)
        assert set(dealt.tolist()) == set(range(shards))
        # the longest-processing-time rule: no shard above the mean by more than the largest item
        assert loads.max() <= loads.mean() + cost.max()
        assert loads.max() / loads.mean() < 1.01  # many small items: nearly equal
        free = np.bincount(dealt[cost == 0], minlength=shards)  # the cells not simulated, spread evenly
        assert free.max() - free.min() <= 1
    # contiguous ranges of the default map would not be: its unstable cells are in the first rows
    plan = map_plan(DEFAULT_MAP, PAPER_MODE, CONTACT, PULSE, 4)
    loads = np.bincount(plan["shard"], weights=plan["max_duration_s"], minlength=4)
    assert loads.max() / loads.mean() < 1.001
    ranges = [
        plan["max_duration_s"][shard_range(DEFAULT_MAP, s, 4).start : shard_range(DEFAULT_MAP, s, 4).stop].sum()
        for s in range(4)
    ]
    assert max(ranges) / np.mean(ranges) > 1.3


def test_amplitude_scales_with_the_preload():
    spec = replace(
        DEFAULT_MAP,
        parameter="normal_force",
        start=20.0,
        stop=160.0,
        points=4,
        spacing="log",
        tau_min_s=0.000295,
        tau_max_s=0.000305,
        tau_points=3,
    )
    out = map_cells(spec, PAPER_MODE, CONTACT, PULSE, range(12))
    bounded = out["status"] == "bounded"
    assert bounded.all()
    per_newton = out["amplitude_m"] / out["parameter_value"]
    for j in range(3):
        column = per_newton[j::3]
        np.testing.assert_allclose(column, column[0], rtol=3e-3)


def test_shard_ranges_cover_every_cell_once():
    cells = [c for s in range(5) for c in shard_range(SMALL, s, 5)]
    assert cells == list(range(SMALL.points * SMALL.tau_points))
    with pytest.raises(ValueError):
        shard_range(SMALL, 5, 5)


# --- the map's cells as periodic orbits --------------------------------------------------------------------------

BAND = replace(
    DEFAULT_MAP,
    points=4,
    start=2.5e7,
    stop=3.5e7,
    spacing="linear",
    tau_min_s=0.00029,
    tau_max_s=0.00032,
    tau_points=8,
    max_duration_s=3.0,
)


@pytest.fixture(scope="module")
def band_cells():
    cells = range(BAND.points * BAND.tau_points)
    return map_cells(BAND, PAPER_MODE, CONTACT, PULSE, cells), map_orbit_cells(BAND, PAPER_MODE, CONTACT, cells)


def test_every_settled_cell_has_its_stable_orbit(band_cells):
    """Where the simulation settled, the orbit computation finds a stable orbit of the same amplitude and pitch
    (to the simulation's settling tolerance); where the chart is stable it finds none."""
    sim, orb = band_cells
    bounded = sim["status"] == "bounded"
    assert bounded.sum() >= 8
    assert (orb["orbit_status"][bounded] == "stable orbit").all()
    assert np.allclose(sim["amplitude_m"][bounded], orb["orbit_amplitude_m"][bounded], rtol=0.05)
    assert np.allclose(sim["freq_hz"][bounded], orb["orbit_freq_hz"][bounded], rtol=2e-3)
    stable = sim["unstable_roots"] == 0
    assert (orb["orbit_status"][stable] == "equilibrium stable").all()
    summary = orbit_map_summary(sim, orb)
    assert summary["simulated_bounded_without_stable_orbit"] == 0
    assert sum(summary["simulation_vs_orbit"].values()) == summary["cells"]
    ns = summary["not_settled"]
    assert ns["slowly_attracting_stable_orbit"] + ns["no_stable_orbit"] + ns["other"] == ns["cells"]


def test_cells_past_the_band_edge_have_no_stable_orbit(band_cells):
    """Past the exact edge (0.000310436 s at k_n = 3e7, squeal_delay.orbits) the simulations grow unbounded."""
    sim, orb = band_cells
    grew = sim["status"] == "unbounded"
    assert grew.any()
    assert not (orb["orbit_status"][grew] == "stable orbit").any()


def test_orbit_shards_deal_whole_rows_and_join_to_the_unsharded_map(band_cells):
    """Orbit shards take every shards-th row whole (a row is one sweep along the delay); joined by
    gather_shards they are the map computed in one piece, cell for cell."""
    dealt = [orbit_shard_cells(BAND, s, 3) for s in range(3)]
    assert sorted(np.concatenate(dealt).tolist()) == list(range(BAND.points * BAND.tau_points))
    for s, cells in enumerate(dealt):
        assert set(np.unique(cells // BAND.tau_points)) == set(range(s, BAND.points, 3))
    with pytest.raises(ValueError, match="shard"):
        orbit_shard_cells(BAND, 3, 3)
    _, whole = band_cells
    parts = [map_orbit_cells(BAND, PAPER_MODE, CONTACT, cells) for cells in dealt]
    joined = {k: np.concatenate([p[k] for p in parts]) for k in whole}
    order = np.argsort(joined["cell"])
    for k, v in whole.items():
        np.testing.assert_array_equal(joined[k][order], v)


@pytest.mark.slow
def test_a_preload_map_scales_one_row_of_orbits():
    """Rows of a preload map differ only in N0, which scales the orbit; checked against a direct computation."""
    from squeal_delay.orbits.orbit import periodic_orbit

    spec = replace(BAND, parameter="normal_force", start=10.0, stop=200.0, points=3, tau_points=3)
    cols = map_orbit_cells(spec, PAPER_MODE, CONTACT, range(9))
    _, delays = map_axes(spec)
    for cell in range(9):
        i, j = divmod(cell, 3)
        force = map_axes(spec)[0][i]
        direct = periodic_orbit(PAPER_MODE, delays[j], ContactSeparation(force, 0.3, 0.1)).point
        if direct is None:
            assert cols["orbit_status"][cell] != "stable orbit"
            continue
        assert cols["orbit_amplitude_m"][cell] == pytest.approx(max(direct.x_max_m, -direct.x_min_m), rel=1e-9)
