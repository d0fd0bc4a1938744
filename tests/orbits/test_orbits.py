"""Squeal limit cycles as periodic orbits, checked against long simulations by the independent engine.

The expected values come from :func:`squeal_delay.simulation.simulate.simulate` (fixed-step RK4, Hermite history)
run at a
small step until the cycle repeats, read with a cubic Hermite spline through the stored (x, v); from the
direct method's crossings (:mod:`squeal_delay.stability.direct`); and from the issue's settled simulation of the paper's
mode (tau = 0.3 ms, N0 = 50 N, mu = 0.3, m = 0.1 kg: x_max 1.2221e-5 m, x_min -1.1109e-5 m, 1689.06 Hz).
"""

import math

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.orbits.bands import band_edge_rows, band_end, describing_function_edge, stable_band
from squeal_delay.orbits.collocation import DEGREE, _residual, _solve
from squeal_delay.orbits.continuation import BIRTH_EPS, coupling_branches, orbit_branches
from squeal_delay.orbits.guesses import _df_guesses, _start
from squeal_delay.orbits.orbit import periodic_orbit
from squeal_delay.orbits.points import _Scale
from squeal_delay.orbits.rows import _secant
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.simulate import simulate
from squeal_delay.stability.direct import analyse, minimum_destabilizing_delay

CONTACT = ContactSeparation(50.0, 0.3, 0.1)
DT = 5e-7


def settled_cycle(mode, delay_s, contact, multiplier, dt=DT, periods=6):
    """x_max, x_min and frequency of the cycle a simulation settles on, and how much its last peaks still vary.

    The run starts with a pulse that puts the response near the contact's opening amplitude, then lasts as many
    periods as the slowest multiplier needs to fall to 1e-11 (the test passes in the multiplier, which only sets
    the run length: an error in it makes the run too short, and the spread check fails). The settled peaks still
    jitter by about 1e-7 at this step: the kink of max() falls at a different place inside a step every period,
    where the fixed-step engine is of order about 2.8, so "settled" means the last peaks agree to 1e-6."""
    c = contact.friction_coefficient * contact.normal_force_N / (contact.modal_mass_kg * abs(mode.coupling_per_s2))
    wn = mode.natural_frequency_rad_s
    pulse = Excitation(2.0 * c * wn / 1e-4, 1e-3, 1e-4)
    period = 1.0 / mode.natural_frequency_hz
    settle = math.log(1e-11) / math.log(max(multiplier, 0.5))
    duration = 0.05 + (settle + 60) * period * 1.3
    r = simulate(mode, delay_s, duration, dt, "hermite", pulse, contact)
    keep = r.t_s > r.t_s[-1] - (periods + 1) * period * 1.3
    spline = CubicHermiteSpline(r.t_s[keep], r.x_m[keep], r.v_m_s[keep])
    turns = spline.derivative().roots(extrapolate=False)
    values = spline(turns)
    peaks, troughs = values[values > 0], values[values < 0]
    ups = [z for z in spline.roots(extrapolate=False) if spline.derivative()(z) > 0]
    freq = (len(ups) - 1) / (ups[-1] - ups[0])
    spread = max(np.ptp(peaks[-periods:]) / peaks[-1], np.ptp(troughs[-periods:]) / abs(troughs[-1]))
    return peaks[-1], troughs[-1], freq, spread


# --- the paper's mode ----------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper_orbit():
    return periodic_orbit(PAPER_MODE, 0.0003, CONTACT)


def test_paper_point_has_the_issues_settled_values(paper_orbit):
    p = paper_orbit.point
    assert paper_orbit.status == "orbit" and p.stable
    assert p.x_max_m == pytest.approx(1.2221e-5, rel=5e-5)
    assert p.x_min_m == pytest.approx(-1.1109e-5, rel=5e-5)
    assert p.freq_hz == pytest.approx(1689.06, abs=0.005)


def test_paper_point_agrees_with_a_long_simulation(paper_orbit):
    p = paper_orbit.point
    x_max, x_min, freq, spread = settled_cycle(PAPER_MODE, 0.0003, CONTACT, p.floquet_max_abs)
    assert spread < 1e-6
    assert x_max == pytest.approx(p.x_max_m, rel=1e-5)
    assert x_min == pytest.approx(p.x_min_m, rel=1e-5)
    assert freq == pytest.approx(p.freq_hz, rel=1e-7)
    assert p.trivial_multiplier_error < 1e-8


def test_floquet_multiplier_is_the_simulations_rate_of_approach(paper_orbit):
    """Near the cycle the distance to it shrinks by the largest non-trivial multiplier each period (real and
    positive here, the others below 0.01): the slope of log|peak - settled peak| over the peaks of a simulation,
    read while the distance is well above the engine's jitter (1e-7 of the peak)."""
    mu = paper_orbit.point.floquet_max_abs
    c = 5e-6
    pulse = Excitation(2.0 * c * PAPER_MODE.natural_frequency_rad_s / 1e-4, 1e-3, 1e-4)
    r = simulate(PAPER_MODE, 0.0003, 0.3, DT, "hermite", pulse, CONTACT)
    spline = CubicHermiteSpline(r.t_s, r.x_m, r.v_m_s)
    turns = spline.derivative().roots(extrapolate=False)
    values = spline(turns)
    peaks, times = values[values > 0], turns[values > 0]
    settled = peaks[-1]
    window = (times > 0.01) & (np.abs(peaks - settled) > 1e-4 * settled)
    slope = np.polyfit(np.arange(window.sum()), np.log(np.abs(peaks[window] - settled)), 1)[0]
    assert window.sum() > 30
    assert math.exp(slope) == pytest.approx(mu, abs=2e-4)


@pytest.mark.slow
def test_no_orbit_below_the_first_crossing_and_none_stable_past_the_edge():
    tau_star = minimum_destabilizing_delay(PAPER_MODE)
    below = periodic_orbit(PAPER_MODE, tau_star * 0.999, CONTACT)
    assert below.status == "no_orbit_equilibrium_stable" and below.point is None
    (branch,) = orbit_branches(PAPER_MODE, CONTACT, 0.00028, 0.00032)
    edge = branch.bifurcations[-1]
    assert edge.kind == "edge" and branch.end == "edge"
    assert branch.birth == pytest.approx(tau_star, rel=1e-12)
    past = periodic_orbit(PAPER_MODE, edge.point.delay_s * 1.001, CONTACT)
    assert past.status == "unbounded" or not past.point.stable
    inside = periodic_orbit(PAPER_MODE, edge.point.delay_s * 0.999, CONTACT)
    assert inside.status == "orbit" and inside.point.stable


def amplitude_growth_per_period(mode, delay_s, periods=200):
    """Growth of the peak displacement per period far above the contact's opening amplitude, where the model is
    the homogeneous one of the band's edge, max(k_n x(t - tau), 0) (simulated with a tiny preload)."""
    tiny = ContactSeparation(1e-9, 0.3, 0.1)
    period = 1.0 / mode.natural_frequency_hz
    r = simulate(mode, delay_s, 0.02 + periods * period, 1e-6, "hermite", Excitation(1e4, 1e-3, 1e-4), tiny)
    keep = r.t_s > 0.02
    spline = CubicHermiteSpline(r.t_s[keep], r.x_m[keep], r.v_m_s[keep])
    values = spline(spline.derivative().roots(extrapolate=False))
    peaks = values[values > 0]
    return (peaks[-1] / peaks[len(peaks) // 2]) ** (1.0 / (len(peaks) - 1 - len(peaks) // 2))


@pytest.mark.slow
def test_band_edge_is_where_the_homogeneous_growth_changes_sign():
    """At eps = 0 the orbit has infinite amplitude: the edge tau_e is where large vibrations stop decaying.
    Simulated well above the opening amplitude, they shrink just below tau_e and grow just above it."""
    (branch,) = orbit_branches(PAPER_MODE, CONTACT, 0.00028, 0.00032)
    tau_e = branch.bifurcations[-1].point.delay_s
    assert tau_e == pytest.approx(0.0003104362, rel=1e-8)  # "a little above 0.00031 s" (the issue's map)
    assert (
        amplitude_growth_per_period(PAPER_MODE, tau_e * 0.998)
        < 1.0
        < amplitude_growth_per_period(PAPER_MODE, tau_e * 1.002)
    )


@pytest.mark.slow
def test_describing_function_edge_is_the_half_coupling_crossing_and_wrong():
    (branch,) = orbit_branches(PAPER_MODE, CONTACT, 0.00028, 0.00032)
    df = describing_function_edge(branch, PAPER_MODE)
    half = ModeParameters(1500.0, 0.005, 1.5e7)
    assert df == pytest.approx(minimum_destabilizing_delay(half), rel=1e-12)
    (row,) = band_edge_rows([branch], PAPER_MODE)
    assert row["end"] == "edge" and row["df_edge_error"] == pytest.approx(df - row["end_value"])
    assert row["band_start_kind"] == "birth" and row["band_start"] == branch.birth
    assert abs(row["df_edge_error"]) > 1e-6  # the describing function misplaces the edge by microseconds


def test_amplitude_scales_with_the_preload_and_shape_does_not():
    """Positive homogeneity: x scales with mu N0 / m; the period and the multipliers do not change."""
    a = periodic_orbit(PAPER_MODE, 0.0003, CONTACT).point
    b = periodic_orbit(PAPER_MODE, 0.0003, ContactSeparation(200.0, 0.45, 0.3)).point
    factor = (200.0 * 0.45 / 0.3) / (50.0 * 0.3 / 0.1)
    assert b.x_max_m == pytest.approx(factor * a.x_max_m, rel=1e-12)
    assert b.x_min_m == pytest.approx(factor * a.x_min_m, rel=1e-12)
    assert b.freq_hz == pytest.approx(a.freq_hz, rel=1e-13)
    assert b.floquet_max_abs == pytest.approx(a.floquet_max_abs, rel=1e-10)


@pytest.mark.slow
def test_branch_is_born_at_the_crossing_with_its_frequency():
    (branch,) = orbit_branches(PAPER_MODE, CONTACT, 0.00028, 0.00032)
    first = branch.points[0]
    crossing = analyse(PAPER_MODE, 0.0003).crossings[0]
    assert first.freq_hz == pytest.approx(crossing.freq_hz, rel=1e-5)
    assert first.delay_s == pytest.approx(crossing.delay_s, rel=1e-5)
    assert first.x_max_m == pytest.approx(5e-6 / BIRTH_EPS, rel=1e-12)  # w max 1 at eps = BIRTH_EPS
    assert all(p.stable for p in branch.points[:-1])


def test_coupling_branch_is_born_where_the_direct_method_puts_a_crossing():
    (branch,) = coupling_branches(PAPER_MODE, CONTACT, 0.0003, 5e5, 1.2e8)
    assert min(
        analyse(ModeParameters(1500.0, 0.005, branch.birth), 0.0004).crossings, key=lambda c: abs(c.delay_s - 0.0003)
    ).delay_s == pytest.approx(0.0003, rel=1e-10)
    assert branch.end == "edge"
    kn_edge = branch.bifurcations[-1].point.coupling_per_s2
    assert describing_function_edge(branch, PAPER_MODE) == 2 * branch.birth
    mode = ModeParameters(1500.0, 0.005, kn_edge)
    assert amplitude_growth_per_period(ModeParameters(1500.0, 0.005, kn_edge * 0.997), 0.0003) < 1.0
    assert amplitude_growth_per_period(ModeParameters(1500.0, 0.005, kn_edge * 1.003), 0.0003) > 1.0
    inside = periodic_orbit(ModeParameters(1500.0, 0.005, 0.5 * (branch.birth + kn_edge)), 0.0003, CONTACT)
    assert inside.status == "orbit" and inside.point.stable
    del mode


# --- random modes --------------------------------------------------------------------------------------------


def random_band_points(seed, count):
    """Seeded modes across the sweeps' ranges (f_n 700-3000 Hz, zeta 0.001-0.05, k_n of either sign up to
    1.2e8), each with a point inside its first bounded band, chosen as a fraction of the band's width."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        fn = rng.uniform(700, 3000)
        zeta = 10 ** rng.uniform(-3, math.log10(0.05))
        wn2 = (2 * math.pi * fn) ** 2
        kn = rng.choice([1.0, -1.0]) * wn2 * rng.uniform(4 * zeta, 0.9)
        if abs(kn) > 1.2e8:
            continue
        mode = ModeParameters(fn, zeta, kn)
        try:
            tau_star = minimum_destabilizing_delay(mode)
        except ValueError:
            continue
        if not (40 * DT < tau_star < 4.0 / fn):  # delays the simulation's step resolves
            continue
        branches = orbit_branches(mode, CONTACT, tau_star * (1 - 1e-9), tau_star * (1 + 1e-9))
        branch = next((b for b in branches if b.birth == pytest.approx(tau_star, rel=1e-12)), None)
        if branch is None or branch.end != "edge" or not branch.points[0].stable:
            continue
        edge = band_end(branch)[1].delay_s
        frac = rng.uniform(0.1, 0.6)
        out.append((mode, tau_star + frac * (edge - tau_star)))
    return out


NEGATIVE_COUPLING = ModeParameters(1595.02, 0.04776, -3.4767e7)  # tau* = 28 us: resolved by the step


@pytest.fixture(scope="module")
def band_points():
    points = random_band_points(20261216, 6)
    (branch,) = [b for b in orbit_branches(NEGATIVE_COUPLING, CONTACT, 1e-5, 3e-5) if b.points and b.points[0].stable]
    edge = band_end(branch)[1].delay_s
    return points + [(NEGATIVE_COUPLING, branch.birth + 0.3 * (edge - branch.birth))]


@pytest.mark.slow
@pytest.mark.parametrize("index", range(7))
def test_random_band_points_agree_with_long_simulations(band_points, index):
    mode, delay_s = band_points[index]
    orbit = periodic_orbit(mode, delay_s, CONTACT)
    assert orbit.status == "orbit" and orbit.point.stable
    p = orbit.point
    assert p.trivial_multiplier_error < 1e-8
    x_max, x_min, freq, spread = settled_cycle(mode, delay_s, CONTACT, p.floquet_max_abs)
    assert spread < 1e-6
    assert x_max == pytest.approx(p.x_max_m, rel=1e-5)
    assert x_min == pytest.approx(p.x_min_m, rel=1e-5)
    assert freq == pytest.approx(p.freq_hz, rel=1e-7)


# --- the method --------------------------------------------------------------------------------------------------


def solved(intervals, levels, degree=DEGREE):
    scale = _Scale.of(PAPER_MODE, CONTACT)
    ((period, eps),) = _df_guesses(scale.zeta, scale.k, scale.omega_n * 0.0003)
    start = _start(period, eps, scale.omega_n * 0.0003, scale.k, intervals, degree)
    s = _solve(start, scale.zeta, ("period", "eps"), levels=levels, intervals=intervals)
    return s.eps, s.period


def test_switching_times_on_the_mesh_restore_the_collocation_order():
    """With the switching times' images s_i + l tau (l = 1..3) as mesh points the error falls to 1e-12 at 24
    intervals; with only l = 1 it falls algebraically (the weaker kinks at l >= 2 lie inside intervals); on a
    uniform mesh (levels = 0) the kink inside an interval leaves errors of 1e-5..1e-4 however fine the mesh."""
    ref_eps, _ = solved(48, 3, 8)

    def error(n, levels):
        return abs(solved(n, levels)[0] / ref_eps - 1)

    assert error(12, 3) < 1e-9 and error(24, 3) < 1e-11
    assert min(error(n, 0) for n in (12, 24, 48)) > 1e-6
    first = [error(n, 1) for n in (8, 16, 32, 64)]
    order = -np.polyfit(np.log([8, 16, 32, 64]), np.log(first), 1)[0]
    assert order > 3.0 and first[-1] > 10 * error(24, 3)


def test_a_row_start_extrapolated_from_two_neighbours_is_second_order_and_finds_the_same_orbit():
    """The row sweep of the map starts a delay from the line through its two left neighbours' orbits (mesh
    breakpoints and node values alike). With the neighbours h apart, that start's collocation residual falls as
    h^2 and the nearest neighbour's alone as h (both measured by the residual, against solves from the describing
    function's guess at every delay); solved from either start it is the directly solved orbit to 1e-9."""
    scale = _Scale.of(PAPER_MODE, CONTACT)

    def from_guess(tau):
        ((period, eps),) = _df_guesses(scale.zeta, scale.k, tau)
        return _solve(_start(period, eps, tau, scale.k), scale.zeta, ("period", "eps"))

    def size(s):
        return np.max(np.abs(_residual(s, scale.zeta, jacobian=False)[0]))

    sizes = []
    for h in (2e-7, 1e-7, 5e-8):
        taus = scale.omega_n * np.array([0.0003, 0.0003 + h, 0.0003 + 2 * h])
        s0, s1, direct = (from_guess(t) for t in taus)
        line, plain = _secant([s0], s1, taus[2], scale.zeta), _secant([], s1, taus[2], scale.zeta)
        assert plain.mesh is s1.mesh and plain.delay == taus[2] and line.mesh is not s1.mesh
        sizes.append((size(line), size(plain)))
        for start in (line, plain):
            s = _solve(start, scale.zeta, ("period", "eps"))
            assert s.period == pytest.approx(direct.period, rel=1e-9) and s.eps == pytest.approx(direct.eps, rel=1e-9)
    line, plain = np.log2(np.array(sizes)).T
    assert np.all(np.diff(line) < -1.8) and np.all(np.abs(np.diff(plain) + 1) < 0.2)


def test_bad_arguments_are_refused_with_the_limit():
    with pytest.raises(ValueError, match="periods of the"):
        periodic_orbit(PAPER_MODE, 0.5, CONTACT)
    with pytest.raises(ValueError, match="delay_s must be"):
        periodic_orbit(PAPER_MODE, -1.0, CONTACT)
    with pytest.raises(ValueError, match="0 < start < stop"):
        orbit_branches(PAPER_MODE, CONTACT, 0.0004, 0.0003)


@pytest.mark.slow
def test_a_branch_born_unstable_gains_stability_at_a_torus_bifurcation():
    """On the paper's third lobe the branch born at 1.444 ms is unstable (the equilibrium has other unstable
    roots) until a torus bifurcation at 1.4927 ms, then stable up to its edge. A simulation between birth and
    torus grows without bound; one past the torus settles on the orbit's amplitude."""
    (branch,) = [b for b in orbit_branches(PAPER_MODE, CONTACT, 0.00144, 0.00145) if b.birth < 0.00145]
    start_kind, start, end_kind, end = stable_band(branch)
    assert not branch.points[0].stable and start_kind == "torus" and end_kind == "edge"
    torus = next(f for f in branch.bifurcations if f.kind == "torus")
    assert abs(abs(torus.multiplier) - 1) < 1e-6 and abs(torus.multiplier.imag) > 0.1
    before, after = 0.5 * (branch.birth + start.delay_s), 0.5 * (start.delay_s + end.delay_s)
    pulse = Excitation(2.0 * 5e-6 * PAPER_MODE.natural_frequency_rad_s / 1e-4, 1e-3, 1e-4)
    grew = simulate(PAPER_MODE, before, 1.0, 1e-6, "hermite", pulse, CONTACT)
    assert np.max(np.abs(grew.x_m)) > 1e6 * 5e-6
    orbit = periodic_orbit(PAPER_MODE, after, CONTACT).point
    assert orbit.stable
    x_max, _, freq, spread = settled_cycle(PAPER_MODE, after, CONTACT, orbit.floquet_max_abs, dt=1e-6)
    assert spread < 1e-5
    assert x_max == pytest.approx(orbit.x_max_m, rel=1e-5) and freq == pytest.approx(orbit.freq_hz, rel=1e-7)
