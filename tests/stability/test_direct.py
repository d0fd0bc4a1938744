"""The direct method (Sec. 2.2) against the paper's printed digits, closed forms and the spectral roots."""

import cmath
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from squeal_delay.model.mode import PAPER_MODE, ModeParameters, characteristic_function
from squeal_delay.stability.direct import (
    analyse,
    crossing_frequencies,
    minimum_destabilizing_delay,
    unstable_roots_delay_free,
)
from squeal_delay.stability.spectrum import (
    newton_refine,
    rightmost_roots,
    root_radius_bound,
    roots_right_of,
    unstable_root_count,
)
from tests.strategies import modes

PAPER = analyse(PAPER_MODE, 0.0035)


def omega_squared_roots(mode):
    """Closed form of the magnitude condition, by numpy's polynomial roots (a second route)."""
    n, wn2, kn = mode.damping_rate_1_s, mode.natural_frequency_rad_s**2, mode.coupling_per_s2
    roots = np.roots([1.0, 4 * n * n - 2 * wn2, wn2 * wn2 - kn * kn])
    return sorted(r.real for r in roots if abs(r.imag) < 1e-9 * wn2 and r.real > 1e-9 * wn2)


def phase_delays(mode, omega, tau_max):
    """Crossing delays from the phase of exp(-i omega tau) = (omega_n^2 - omega^2 + 2 i n omega) / k_n,
    without the Rekasius substitution."""
    n, wn2, kn = mode.damping_rate_1_s, mode.natural_frequency_rad_s**2, mode.coupling_per_s2
    phase = (-cmath.phase(complex(wn2 - omega * omega, 2 * n * omega) / kn)) % (2 * math.pi)
    out, l = [], 0
    while (phase + 2 * math.pi * l) / omega <= tau_max:
        out.append((phase + 2 * math.pi * l) / omega)
        l += 1
    return out


# --- the paper's printed values (Sec. 3.1, Table 1) -------------------------------------------------


def test_rekasius_pairs_reproduce_every_printed_digit():
    (w2, w1) = PAPER.frequencies  # ascending omega: w2 = 7670..., w1 = 10899...
    assert round(w1.omega_rad_s, 5) == 10899.94704
    assert f"{w1.rekasius_T_s:.6g}" == "-0.00535678"
    assert round(w2.omega_rad_s, 5) == 7670.40749
    assert f"{w2.rekasius_T_s:.6g}" == "-1.57102e-06"


def test_table1_frequencies_and_tendencies():
    w2, w1 = PAPER.frequencies
    assert round(w1.freq_hz, 2) == 1734.78 and w1.root_tendency == +1
    assert round(w2.freq_hz, 2) == 1220.78 and w2.root_tendency == -1


def test_table1_up_to_3_5_ms():
    """All crossings up to 3.5 ms; the paper prints eight of them (two omitted: found by hand from
    tau_l = (2/omega)(atan(omega T) + l pi) for l = 5, 6 of the 1734.78 Hz sequence)."""
    taus = [c.delay_s for c in PAPER.crossings]
    expected = sorted(
        phase_delays(PAPER_MODE, 10899.947041432297, 0.0035) + phase_delays(PAPER_MODE, 7670.407490454388, 0.0035)
    )
    np.testing.assert_allclose(taus, expected, rtol=1e-12)
    assert [c.root_tendency for c in PAPER.crossings] == [1, -1, 1, 1, -1, 1, -1, 1, 1, -1]
    assert [c.unstable_after for c in PAPER.crossings] == [2, 0, 2, 4, 2, 4, 2, 4, 6, 4]
    # Sec. 3.1: stable for 0 <= tau < 0.000291 s and 0.00081 < tau < 0.00086 s (digits as printed, cut)
    (a, b), (c, d) = PAPER.stable_intervals()
    assert a == 0.0 and math.floor(b * 1e6) == 291
    assert math.floor(c * 1e5) == 81 and math.floor(d * 1e5) == 86


def test_minimum_delay_by_bisection_on_the_spectral_rightmost_root():
    lo, hi = 0.0002, 0.0004
    for _ in range(45):
        mid = 0.5 * (lo + hi)
        if rightmost_roots(PAPER_MODE, mid, 1)[0].real > 0:
            hi = mid
        else:
            lo = mid
    assert minimum_destabilizing_delay(PAPER_MODE) == pytest.approx(0.5 * (lo + hi), rel=1e-9)


# --- closed forms and internal consistency ------------------------------------------------------------


@settings(max_examples=60, deadline=None, derandomize=True)
@given(modes())
def test_crossings_are_roots_on_the_axis(mode):
    regime, freqs = crossing_frequencies(mode)
    np.testing.assert_allclose([f.omega_rad_s**2 for f in freqs], omega_squared_roots(mode), rtol=1e-9)
    tau_max = 20 * 2 * math.pi / mode.natural_frequency_rad_s
    analysis = analyse(mode, tau_max)
    for c in analysis.crossings:
        s = 1j * c.omega_rad_s
        scale = c.omega_rad_s**2 + mode.natural_frequency_rad_s**2 + abs(mode.coupling_per_s2)
        assert abs(characteristic_function(s, c.delay_s, mode)) <= 1e-12 * scale
    for f in freqs:
        taus = [c.delay_s for c in analysis.crossings if c.omega_rad_s == f.omega_rad_s]
        if mode.damping_rate_1_s == 0 and abs(f.rekasius_T_s) == 0:
            taus = [0.0] + taus
        np.testing.assert_allclose(
            taus, phase_delays(mode, f.omega_rad_s, tau_max)[: len(taus)], rtol=1e-10, atol=1e-15
        )


@settings(max_examples=60, deadline=None, derandomize=True)
@given(modes())
def test_root_tendency_follows_the_frequency_ordering(mode):
    """Invariance: the larger crossing frequency always destabilizes, the smaller stabilizes."""
    _, freqs = crossing_frequencies(mode)
    squares = omega_squared_roots(mode)
    for f in freqs:
        vertex = mode.natural_frequency_rad_s**2 - 2 * mode.damping_rate_1_s**2
        assert f.root_tendency == (1 if f.omega_rad_s**2 > vertex else -1), squares
    analysis = analyse(mode, 10 * 2 * math.pi / mode.natural_frequency_rad_s)
    for c in analysis.crossings:
        assert c.root_tendency == next(f.root_tendency for f in freqs if f.omega_rad_s == c.omega_rad_s)


@pytest.mark.parametrize("index", range(6))
def test_root_tendency_matches_the_moving_root(index):
    c = PAPER.crossings[index]
    h = 1e-8
    after = newton_refine(1j * c.omega_rad_s, PAPER_MODE, c.delay_s + h).value
    before = newton_refine(1j * c.omega_rad_s, PAPER_MODE, c.delay_s - h).value
    assert np.sign(after.real - before.real) == c.root_tendency
    assert before.real * c.root_tendency < 0 < after.real * c.root_tendency


# --- the count, against the spectral roots, over every regime ----------------------------------------


def _delays_away_from_crossings(analysis, fractions):
    tau_max = analysis.tau_max_s
    marks = np.array([0.0] + [c.delay_s for c in analysis.crossings])
    return [u * tau_max for u in fractions if np.min(np.abs(marks - u * tau_max)) > 2e-3 * tau_max]


@pytest.mark.slow
@settings(max_examples=150, deadline=None, derandomize=True)
@given(modes(), st.lists(st.floats(0.0, 1.0), min_size=6, max_size=6))
def test_direct_count_equals_spectral_count(mode, fractions):
    tau_max = min(0.004, 120.0 / root_radius_bound(mode, 0.0))
    analysis = analyse(mode, tau_max)
    for tau in _delays_away_from_crossings(analysis, fractions):
        assert analysis.unstable_count(tau) == unstable_root_count(mode, tau), (mode, tau, analysis.regime)


@pytest.mark.parametrize(
    "regime", ["two_frequencies", "one_frequency", "no_crossing", "undamped", "negative_coupling", "overdamped"]
)
def test_every_regime_is_reached(regime):
    """The strategy really produces each regime (else the property tests would not cover it)."""
    found = set()
    examples = []

    @settings(max_examples=30, deadline=None, derandomize=True)
    @given(modes(regime))
    def collect(mode):
        examples.append(mode)
        found.add(analyse(mode, 1e-3).regime)

    collect()
    expected = {
        "two_frequencies": {"two_frequencies"},
        "negative_coupling": {"two_frequencies"},
        "one_frequency": {"one_frequency"},
        "no_crossing": {"no_crossing"},
        "undamped": {"two_frequencies", "one_frequency"},
        "overdamped": {"no_crossing", "one_frequency"},
    }[regime]
    assert found == expected


# --- special cases named in the issue -----------------------------------------------------------------


def test_no_crossing_is_delay_independent():
    n = PAPER_MODE.damping_rate_1_s
    wn = PAPER_MODE.natural_frequency_rad_s
    mode = ModeParameters(1500.0, 0.005, 0.5 * 2 * n * math.sqrt(wn * wn - n * n))
    a = analyse(mode, 0.01)
    assert a.regime == "no_crossing" and a.crossings == () and a.stable_intervals() == [(0.0, 0.01)]
    for tau in (0.0003, 0.002, 0.0071):
        assert rightmost_roots(mode, tau, 1)[0].real < 0


def test_double_root_boundary_has_no_crossing():
    n = PAPER_MODE.damping_rate_1_s
    wn = PAPER_MODE.natural_frequency_rad_s
    mode = ModeParameters(1500.0, 0.005, 2 * n * math.sqrt(wn * wn - n * n))
    a = analyse(mode, 0.005)
    assert a.regime == "double_root" and a.crossings == ()
    assert any("double root" in note for note in a.notes)
    # At the touching delays the rightmost root sits on the axis; elsewhere it is to the left.
    omega = math.sqrt(wn * wn - 2 * n * n)
    touch = phase_delays(mode, omega, 0.005)[1]
    assert abs(rightmost_roots(mode, touch, 1)[0].real) < 1e-3
    for tau in (0.5 * touch, 1.3 * touch):
        assert rightmost_roots(mode, tau, 1)[0].real < 0


def test_coupling_above_stiffness_starts_with_one_unstable_root():
    mode = ModeParameters(1500.0, 0.005, 1e8)
    a = analyse(mode, 0.002)
    assert a.regime == "one_frequency" and unstable_roots_delay_free(mode) == 1
    assert [c.unstable_after for c in a.crossings] == [3, 5, 7, 9][: len(a.crossings)]
    assert unstable_root_count(mode, 1e-4) == 1


def test_zero_root_for_every_delay_is_reported():
    mode = ModeParameters(1500.0, 0.005, (2 * math.pi * 1500.0) ** 2)
    a = analyse(mode, 0.002)
    assert a.zero_root and a.stable_intervals() == []
    assert "s = 0" in a.describe_intervals()
    for tau in (1e-4, 7e-4, 0.0019):
        roots = roots_right_of(mode, tau, -1.0)  # every root right of Re s = -1
        assert min(abs(r.value) for r in roots) < 1e-6
        nonzero = [r for r in roots if abs(r.value) > 1e-6]
        assert a.unstable_count(tau) == sum(r.real > 0 for r in nonzero)


@pytest.mark.parametrize("coupling, after_zero", [(3e7, 0), (-3e7, 2)])
def test_undamped_count_just_after_zero_follows_root_tendency(coupling, after_zero):
    mode = ModeParameters(1500.0, 0.0, coupling)
    a = analyse(mode, 0.001)
    assert a.unstable_at_zero_delay == 0
    assert a.unstable_after_zero_delay == after_zero
    assert unstable_root_count(mode, 2e-5) == after_zero


def test_unstable_count_is_vectorized_and_checked():
    taus = np.array([0.0, 0.0002, 0.0005, 0.00084, 0.0015, 0.0034])
    np.testing.assert_array_equal(PAPER.unstable_count(taus), [0, 0, 2, 0, 4, 4])
    with pytest.raises(ValueError, match="delay_s"):
        PAPER.unstable_count(0.01)


def test_bad_tau_max():
    with pytest.raises(ValueError, match="tau_max_s"):
        analyse(PAPER_MODE, 0.0)
