"""Sweeps of tau* (Sec. 3.2-3.4, Figs 7-10), their boundaries and trends, Fig. 14, and the stability charts."""

import cmath
import math

import numpy as np
import pytest

from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters
from squeal_delay.stability.direct import analyse, crossing_delay_curves, unstable_count_grid
from squeal_delay.stability.sensitivity import (
    SweepSpec,
    boundaries,
    chart_axes,
    linear_fit,
    rightmost_root_along_delay,
    stability_chart,
    sweep,
    sweep_values,
    trend_report,
)
from squeal_delay.stability.spectrum import rightmost_roots, unstable_root_count


def independent_min_delay(f, zeta, kn):
    """tau* by another route: omega from numpy's roots of the quartic in omega (not the closed form),
    each crossing delay from the phase of exp(-i omega tau) (not the Rekasius T), the smallest one whose
    root moves right (sign of d|.|/d omega^2, the invariance property). 0 if unstable at tau = 0."""
    wn = 2 * math.pi * f
    n = zeta * wn
    if kn > wn * wn:
        return 0.0, None
    best = (math.inf, None)
    for r in np.roots([1.0, 0.0, 4 * n * n - 2 * wn * wn, 0.0, wn**4 - kn * kn]):
        if abs(r.imag) > 1e-7 * wn or r.real <= 1e-9 * wn:
            continue
        w = r.real
        if w * w <= wn * wn - 2 * n * n:  # the smaller frequency stabilizes
            continue
        phase = (-cmath.phase(complex(wn * wn - w * w, 2 * n * w) / kn)) % (2 * math.pi)
        best = min(best, (phase / w, w / (2 * math.pi)))
    return best


DEFAULT_SPECS = [
    SweepSpec("natural_frequency", 700.0, 3000.0, 2001, "linear"),
    SweepSpec("damping_ratio", 0.0005, 0.25, 2001, "log"),
    SweepSpec("coupling", 5e5, 1.2e8, 2001, "log"),
]


@pytest.mark.parametrize("spec", DEFAULT_SPECS, ids=lambda s: s.parameter)
def test_sweep_matches_an_independent_computation_point_for_point(spec):
    data = sweep(spec.parameter, sweep_values(spec), PAPER_MODE)
    column = {"natural_frequency": "natural_frequency_hz", "damping_ratio": "damping_ratio", "coupling": "coupling"}[
        spec.parameter
    ]
    base = {"natural_frequency": 1500.0, "damping_ratio": 0.005, "coupling": 3e7}
    for x, tau, onset in zip(data[column], data["min_delay_s"], data["onset_freq_hz"]):
        args = dict(base, **{spec.parameter: x})
        tau_ref, onset_ref = independent_min_delay(args["natural_frequency"], args["damping_ratio"], args["coupling"])
        if math.isinf(tau_ref) or tau_ref == 0.0:
            assert tau == tau_ref and math.isnan(onset)
        else:
            assert tau == pytest.approx(tau_ref, rel=1e-9)
            assert onset == pytest.approx(onset_ref, rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("spec", DEFAULT_SPECS, ids=lambda s: s.parameter)
def test_sweep_against_bisection_on_the_spectral_root(spec):
    """On a sample of each sweep, tau* to 1e-9 relative by bisection on the sign of the rightmost Re s."""
    values = sweep_values(spec)[::250]
    data = sweep(spec.parameter, values, PAPER_MODE)
    field = {
        "natural_frequency": "natural_frequency_hz",
        "damping_ratio": "damping_ratio",
        "coupling": "coupling_per_s2",
    }[spec.parameter]
    for x, tau in zip(values, data["min_delay_s"]):
        mode = ModeParameters(**{**vars_of(PAPER_MODE), field: float(x)})
        if tau == 0.0:
            assert rightmost_roots(mode, 1e-6, 1)[0].real > 0
            continue
        if math.isinf(tau):
            assert all(rightmost_roots(mode, t, 1)[0].real < 0 for t in (1e-4, 5e-4, 2e-3, 6e-3))
            continue
        lo, hi = 0.5 * tau, tau * (1 + 1e-6)  # just past tau*: the unstable window can be narrow
        assert rightmost_roots(mode, lo, 1)[0].real < 0 < rightmost_roots(mode, hi, 1)[0].real
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if rightmost_roots(mode, mid, 1)[0].real > 0 else (mid, hi)
        assert tau == pytest.approx(0.5 * (lo + hi), rel=1e-9)


def vars_of(mode):
    return {
        "natural_frequency_hz": mode.natural_frequency_hz,
        "damping_ratio": mode.damping_ratio,
        "coupling_per_s2": mode.coupling_per_s2,
    }


@pytest.mark.parametrize("parameter", ["natural_frequency", "damping_ratio", "coupling"])
def test_boundaries_are_where_the_regime_changes(parameter):
    field = {
        "natural_frequency": "natural_frequency_hz",
        "damping_ratio": "damping_ratio",
        "coupling": "coupling_per_s2",
    }[parameter]
    found = boundaries(parameter, PAPER_MODE)
    assert found
    for b in found:
        inside = b["value"] * (1 - 1e-7 if b["side"] == "below" else 1 + 1e-7)
        outside = b["value"] * (1 + 1e-7 if b["side"] == "below" else 1 - 1e-7)
        a_in = analyse(ModeParameters(**{**vars_of(PAPER_MODE), field: inside}), 0.01)
        a_out = analyse(ModeParameters(**{**vars_of(PAPER_MODE), field: outside}), 0.01)
        if b["kind"] == "no_crossing":
            assert a_in.regime == "no_crossing" and a_out.regime == "two_frequencies"
        else:
            assert a_in.unstable_at_zero_delay == 1 and a_out.unstable_at_zero_delay == 0


def test_boundary_values_in_closed_form():
    wn = 2 * math.pi * 1500.0
    by_kind = {b["kind"]: b["value"] for b in boundaries("coupling", PAPER_MODE)}
    assert by_kind["unstable_at_zero_delay"] == pytest.approx(wn * wn, rel=1e-15)
    assert by_kind["no_crossing"] == pytest.approx(2 * 0.005 * wn * math.sqrt(wn * wn - (0.005 * wn) ** 2))
    (zc,) = [b["value"] for b in boundaries("damping_ratio", PAPER_MODE)]
    assert 2 * zc * math.sqrt(1 - zc * zc) * wn * wn == pytest.approx(3e7, rel=1e-12)
    f0 = [b["value"] for b in boundaries("natural_frequency", PAPER_MODE) if b["kind"] == "unstable_at_zero_delay"]
    assert f0 == [pytest.approx(math.sqrt(3e7) / (2 * math.pi), rel=1e-15)]


# --- the paper's trends (conclusions 2 and 3, Sec. 3.3) on the default ranges --------------------------


def trend(spec):
    data = sweep(spec.parameter, sweep_values(spec), PAPER_MODE)
    column = "coupling" if spec.parameter == "coupling" else vars_key(spec.parameter)
    expected = {"natural_frequency": "decreasing", "damping_ratio": "increasing", "coupling": "decreasing"}
    return trend_report(data[column], data["min_delay_s"], expected[spec.parameter])


def vars_key(parameter):
    return {"natural_frequency": "natural_frequency_hz", "damping_ratio": "damping_ratio"}[parameter]


def test_min_delay_decreases_with_natural_frequency_except_at_the_tau0_boundary():
    report = trend(DEFAULT_SPECS[0])
    assert report["holds_within_segments"]
    assert [s["kind"] for s in report["segments"]] == ["zero", "finite"]
    (brk,) = report["breaks"]
    assert not brk["follows_trend"]  # tau* jumps up from 0 as f_n passes sqrt(k_n) / (2 pi)
    assert brk["between"][0] <= math.sqrt(3e7) / (2 * math.pi) <= brk["between"][1]


def test_min_delay_increases_with_damping():
    report = trend(DEFAULT_SPECS[1])
    assert report["holds_within_segments"]
    assert [s["kind"] for s in report["segments"]] == ["finite", "inf"]
    assert all(b["follows_trend"] for b in report["breaks"])


def test_min_delay_decreases_with_coupling():
    report = trend(DEFAULT_SPECS[2])
    assert report["holds_within_segments"]
    assert [s["kind"] for s in report["segments"]] == ["inf", "finite", "zero"]
    assert all(b["follows_trend"] for b in report["breaks"])


def test_trend_report_sees_a_real_violation():
    report = trend_report([1, 2, 3, 4], [4.0, 3.0, 3.5, 1.0], "decreasing")
    assert not report["holds_within_segments"] and report["violations"][0]["between"] == [2.0, 3.0]


# --- Fig. 14 ---------------------------------------------------------------------------------------------


def test_fig14_follows_the_rightmost_root_between_the_crossings():
    table = analyse(PAPER_MODE, 0.001).crossings
    start, stop = table[0].delay_s, table[1].delay_s
    data = rightmost_root_along_delay(PAPER_MODE, start, stop, 300)
    assert data["freq_hz"][0] == pytest.approx(table[0].freq_hz, rel=1e-9)  # 1734.78 Hz at tau*
    assert data["freq_hz"][-1] == pytest.approx(table[1].freq_hz, rel=1e-9)  # 1220.78 Hz at 0.000816 s
    assert abs(data["growth_rate_1_s"][0]) < 1e-6 and abs(data["growth_rate_1_s"][-1]) < 1e-6
    assert np.all(data["growth_rate_1_s"][1:-1] > 0)
    for i in (30, 150, 270):
        assert data["growth_rate_1_s"][i] == pytest.approx(
            rightmost_roots(PAPER_MODE, data["delay_s"][i], 1)[0].real, rel=1e-9
        )
    fit = linear_fit(data["delay_s"], data["freq_hz"])
    assert fit["r_squared"] > 0.99 and fit["slope"] < 0  # "approximately linear", quantified


# --- the stability charts ----------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("parameter, spec", [("coupling", DEFAULT_SPECS[2]), ("natural_frequency", DEFAULT_SPECS[0])])
def test_chart_cells_agree_with_spectral_counts(parameter, spec):
    axes = chart_axes(parameter, spec.start, spec.stop, 1000, spec.spacing, 0.004, 1000)
    counts = stability_chart(PAPER_MODE, axes)
    assert counts.shape == (1000, 1000)
    rng = np.random.default_rng(20080516)
    field = {"coupling": "coupling_per_s2", "natural_frequency": "natural_frequency_hz"}[parameter]
    checked = 0
    for i, j in zip(rng.integers(0, 1000, 80), rng.integers(1, 1000, 80)):
        mode = ModeParameters(**{**vars_of(PAPER_MODE), field: float(axes["values"][i])})
        tau = float(axes["delay_s"][j])
        crossings = [c.delay_s for c in analyse(mode, 0.004).crossings]
        if crossings and min(abs(np.array(crossings) - tau)) < 2e-6:
            continue
        assert counts[i, j] == unstable_root_count(mode, tau), (i, j)
        checked += 1
    assert checked >= 70


def test_chart_rows_equal_the_scalar_direct_method():
    taus = np.linspace(0, 0.004, 1000)
    kn = np.geomspace(5e5, 1.2e8, 37)
    grid = unstable_count_grid(taus, ModeArrays.from_parameters(1500.0, 0.005, kn))
    for row, k in zip(grid, kn):
        np.testing.assert_array_equal(row, analyse(ModeParameters(1500.0, 0.005, float(k)), 0.004).unstable_count(taus))


def test_crossing_curves_are_crossings():
    kn = np.geomspace(1e6, 1e8, 9)
    for rt, _, delays in crossing_delay_curves(ModeArrays.from_parameters(1500.0, 0.005, kn), 0.004):
        for k, tau in zip(kn, delays):
            if np.isfinite(tau):
                assert any(
                    abs(c.delay_s - tau) < 1e-12 and c.root_tendency == rt
                    for c in analyse(ModeParameters(1500.0, 0.005, float(k)), 0.004).crossings
                )


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(parameter="mass"),
        dict(start=5.0, stop=1.0),
        dict(points=1),
        dict(spacing="cubic"),
        dict(start=0.0, spacing="log"),
    ],
)
def test_bad_sweep_spec(kwargs):
    args = dict(parameter="coupling", start=1.0, stop=2.0, points=10, spacing="linear") | kwargs
    with pytest.raises(ValueError):
        SweepSpec(**args)
