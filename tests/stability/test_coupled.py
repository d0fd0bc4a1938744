"""Exact stability of coupled models (n degrees of freedom) against independent checks: the one-mode direct method
(the paper's Table 1), spectral collocation of the n-DOF delay equation, and closed forms."""

import math

import numpy as np
import pytest

from squeal_delay.errors import InputError
from squeal_delay.model.coupled import CoupledModel
from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.stability.coupled import analyse_coupled, delay_free_roots
from squeal_delay.stability.coupled_spectrum import (
    coupled_collocation_matrix,
    coupled_collocation_reduced,
    coupled_rightmost_roots,
    coupled_unstable_count,
)
from squeal_delay.stability.direct import analyse
from squeal_delay.stability.spectrum import chebyshev_differentiation


@pytest.mark.parametrize(
    "mode",
    [
        PAPER_MODE,
        ModeParameters(1500.0, 0.005, -3e7),
        ModeParameters(800.0, 0.05, 2e7),
        ModeParameters(2500.0, 0.001, 1e8),
    ],
    ids=["paper", "negative_coupling", "heavily_damped", "light_damping"],
)
def test_one_mode_gives_the_direct_methods_crossings_exactly(mode):
    """n = 1 is Eq. (1): the same crossings (delay, frequency to 1e-12), tendencies and counts as the direct
    method, whose paper example is Table 1."""
    one = analyse(mode, 0.01)
    coupled = analyse_coupled(CoupledModel.from_mode(mode), 0.01)
    assert len(coupled.crossings) == len(one.crossings)
    for a, b in zip(one.crossings, coupled.crossings):
        assert b.delay_s == pytest.approx(a.delay_s, rel=1e-12)
        assert b.omega_rad_s == pytest.approx(a.omega_rad_s, rel=1e-12)
        assert (b.root_tendency, b.unstable_before, b.unstable_after) == (
            a.root_tendency,
            a.unstable_before,
            a.unstable_after,
        )
        assert b.multiplicity == 1
    assert len(coupled.stable_intervals()) == len(one.stable_intervals())
    for (a0, a1), (b0, b1) in zip(one.stable_intervals(), coupled.stable_intervals()):
        assert b0 == pytest.approx(a0, rel=1e-12, abs=0) and b1 == pytest.approx(a1, rel=1e-12)


def test_table_1_by_the_coupled_route():
    """The paper's Table 1 (Sec. 3.1): the first crossing at tau = 0.2914 ms and 1734.8 Hz destabilizes."""
    result = analyse_coupled(CoupledModel.from_mode(PAPER_MODE), 0.01)
    assert result.delay_margin_s == pytest.approx(0.29136e-3, rel=1e-4)
    assert result.onset_freq_hz == pytest.approx(1734.78, rel=1e-5)
    first = result.crossings[0]
    assert (first.root_tendency, first.unstable_before, first.unstable_after) == (1, 0, 2)


def _random_model(n: int, rank_one: bool, seed: int) -> CoupledModel:
    """Modes between 0.5 and 3 kHz, 1 % damping, a mass matrix off the identity, and a friction matrix of rank 1
    (one contact) or full, large enough to destabilize."""
    rng = np.random.default_rng(seed)
    wn = 2 * np.pi * rng.uniform(500, 3000, n)
    q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    a = rng.standard_normal((n, n))
    mass = np.eye(n) + 0.1 * a @ a.T / n
    stiffness = q @ np.diag(wn**2) @ q.T
    damping = q @ np.diag(0.02 * wn) @ q.T
    scale = np.mean(wn**2)
    if rank_one:
        delayed = 0.3 * scale * np.outer(rng.standard_normal(n), rng.standard_normal(n))
    else:
        delayed = 0.2 * scale * rng.standard_normal((n, n)) / math.sqrt(n)
    return CoupledModel(mass, damping, stiffness, delayed)


@pytest.mark.parametrize(
    "n, rank_one, seed",
    [
        (2, True, 0),
        (3, False, 1),
        pytest.param(4, True, 2, marks=pytest.mark.slow),
        pytest.param(5, False, 3, marks=pytest.mark.slow),
        pytest.param(6, True, 4, marks=pytest.mark.slow),
    ],
)
def test_counts_of_the_crossing_table_equal_the_collocation_counts(n, rank_one, seed):
    """Between consecutive crossings the table's count of unstable roots is the collocation's, with multiplicity."""
    model = _random_model(n, rank_one, seed)
    result = analyse_coupled(model, 0.0015)
    assert result.crossings, "a check with no crossing would check nothing"
    edges = [0.0] + [c.delay_s for c in result.crossings if c.delay_s > 0] + [result.tau_max_s]
    middles = [(a + b) / 2 for a, b in zip(edges[:-1], edges[1:]) if b - a > 1e-9]
    for delay in middles[:: max(len(middles) // 4, 1)]:
        assert result.unstable_count(delay) == coupled_unstable_count(model, delay), delay


def test_every_crossing_is_a_root_on_the_axis_where_the_collocation_finds_one():
    """At each crossing's delay the rightmost collocated root pair lies on the axis at the crossing's frequency."""
    model = _random_model(3, True, 5)
    result = analyse_coupled(model, 0.002)
    for c in result.crossings[:4]:
        roots = coupled_rightmost_roots(model, c.delay_s, count=12)
        nearest = min(roots, key=lambda r: abs(r.value - 1j * c.omega_rad_s))
        assert abs(nearest.value - 1j * c.omega_rad_s) <= 1e-8 * c.omega_rad_s
        assert nearest.residual < 1e-12


def test_a_disc_doublet_crosses_twice_at_once():
    """Two identical modes (a symmetric disc's doublet) under one friction matrix each: every crossing has
    multiplicity 2 and moves four roots; the collocation counts them too."""
    mode = PAPER_MODE
    wn = mode.natural_frequency_rad_s
    model = CoupledModel(
        np.eye(2),
        2 * mode.damping_rate_1_s * np.eye(2),
        wn**2 * np.eye(2),
        mode.coupling_per_s2 * np.eye(2),
    )
    result = analyse_coupled(model, 0.001)
    single = analyse(mode, 0.001)
    assert len(result.crossings) == len(single.crossings)
    for a, b in zip(single.crossings, result.crossings):
        assert b.multiplicity == 2 and b.delay_s == pytest.approx(a.delay_s, rel=1e-10)
        assert b.unstable_after == 2 * a.unstable_after
    assert coupled_unstable_count(model, 0.0005) == 4 == result.unstable_count(0.0005)
    doubled = [r for r in coupled_rightmost_roots(model, 0.0005, count=2)]
    assert doubled[0].multiplicity == 2


def test_mode_coupling_flutter_sets_in_where_the_closed_form_says():
    """Hoffmann's minimal model without delay (beta = 0): two modes of one mass, a friction coupling that is not
    symmetric. Undamped, the eigenvalues of M^-1 K(mu) turn complex (flutter) where the discriminant of its
    2 x 2 characteristic polynomial vanishes; the delay-free count jumps from 0 to 2 there."""
    k11, k22, k12 = 1.0e7, 1.3e7, 2.0e6
    structure = np.array([[k11, k12], [k12, k22]])
    friction = np.array([[0.0, 0.0], [1.0e7, 0.0]])  # the normal motion drives the tangential one
    # K(mu) = structure - mu friction: trace^2 - 4 det = 0 at mu*: (k11 - k22)^2 + 4 k12 (k12 - mu k) = 0
    critical = ((k11 - k22) ** 2 + 4 * k12**2) / (4 * k12 * 1.0e7)

    def count(mu):
        model = CoupledModel.from_friction(np.eye(2), np.zeros((2, 2)), structure, friction, mu, delayed_fraction=0.0)
        roots = delay_free_roots(model)
        return int(np.sum(roots.real > 1e-6 * np.abs(roots)))

    assert count(critical * 0.999) == 0 and count(critical * 1.001) == 2
    flutter = CoupledModel.from_friction(
        np.eye(2), 1.0 * np.eye(2), structure, friction, critical * 1.2, delayed_fraction=0.0
    )
    result = analyse_coupled(flutter, 0.01)
    assert result.delay_free_unstable == 2 and result.delay_margin_s == 0.0


def test_a_delay_that_cannot_outweigh_the_damping_never_destabilizes():
    """|D| under the damping's least gain on the axis: no crossing at all, stable at every delay (collocation
    agrees at a few delays)."""
    model = CoupledModel(np.eye(2), 200.0 * np.eye(2), np.diag([4e7, 9e7]), 1e5 * np.array([[0.5, 0.2], [0.1, 0.4]]))
    result = analyse_coupled(model, 0.01)
    assert result.delay_independent and result.delay_margin_s is None and not result.crossings
    assert [coupled_unstable_count(model, d) for d in (1e-4, 1e-3, 5e-3)] == [0, 0, 0]


def test_an_undamped_model_places_its_axis_roots_by_their_tendency_at_zero_delay():
    """C = 0: the delay-free roots lie on the axis; the table starts with tau = 0 rows, and its count for small
    tau > 0 is the collocation's."""
    model = CoupledModel(np.eye(2), np.zeros((2, 2)), np.diag([4e7, 9e7]), 1e6 * np.array([[1.0, 0.3], [0.2, -0.5]]))
    result = analyse_coupled(model, 0.002)
    zero_rows = [c for c in result.crossings if c.delay_s == 0.0]
    assert len(zero_rows) == 2 and all(c.root_tendency != 0 for c in zero_rows)
    assert result.unstable_at_zero_delay == coupled_unstable_count(model, 1e-6)


@pytest.mark.parametrize(
    "matrices, key",
    [
        ((np.eye(2), np.zeros((3, 3)), np.eye(2), np.eye(2)), "damping_N_s_per_m"),
        ((np.zeros((2, 2)), np.zeros((2, 2)), np.eye(2), np.eye(2)), "mass_kg"),
        ((np.eye(2), np.zeros((2, 2)), [[1.0, math.nan], [0.0, 1.0]], np.eye(2)), "stiffness_N_per_m"),
        ((np.eye(2), np.zeros((2, 2)), np.eye(2), [["a", "b"], ["c", "d"]]), "delayed_stiffness_N_per_m"),
        ((np.ones((2, 3)), np.zeros((2, 2)), np.eye(2), np.eye(2)), "mass_kg"),
    ],
)
def test_a_bad_model_is_refused_naming_its_matrix(matrices, key):
    with pytest.raises(InputError) as err:
        CoupledModel(*matrices)
    assert err.value.parameter == key and key in str(err.value)


def test_an_undamped_model_without_delayed_friction_is_not_called_stable():
    """C = 0 and D = 0: the roots +-i omega_k lie on the axis at every delay; the model is marginal, not stable
    at every delay (it was called delay-independently stable)."""
    model = CoupledModel(np.eye(2), np.zeros((2, 2)), np.diag([4e7, 9e7]), np.zeros((2, 2)))
    result = analyse_coupled(model, 0.001)
    assert result.axis_roots_stay and not result.delay_independent
    assert result.stable_intervals() == [] and result.delay_margin_s is None
    roots = coupled_rightmost_roots(model, 0.0005, count=2)
    assert max(abs(r.value.real) for r in roots) < 1e-6 * max(abs(r.value) for r in roots)


def _quasi_polynomial(model: CoupledModel, delay_s: float):
    """det T(s, tau) as a quasi-polynomial in sigma = s / w, sum_k p_k(sigma) exp(-k sigma w tau), for qpmr: its
    coefficients from numpy's determinant on roots of unity by a 2-D DFT (degree <= 2n in sigma, <= n in z)."""
    n, w = model.dof, model.frequency_scale_rad_s()
    m, c = model.mass_kg, model.damping_N_s_per_m / w
    k, d = model.stiffness_N_per_m / w**2, model.delayed_stiffness_N_per_m / w**2
    sigmas = np.exp(2j * np.pi * np.arange(2 * n + 1) / (2 * n + 1))
    zs = np.exp(2j * np.pi * np.arange(n + 1) / (n + 1))
    values = np.array([[np.linalg.det(s * s * m + s * c + k - z * d) for z in zs] for s in sigmas])
    coefficients = (np.fft.fft2(values) / values.size).real  # [power of sigma, power of z]
    return coefficients.T, np.arange(n + 1) * delay_s * w, w


@pytest.mark.filterwarnings("ignore::numpy.exceptions.ComplexWarning")
@pytest.mark.parametrize("n, rank_one, seed", [(1, True, 6), (2, True, 0), (3, False, 1), (3, True, 5)])
def test_qpmr_finds_the_rightmost_roots_and_no_other(n, rank_one, seed):
    """QPmR (Vyhlidal and Zitek's quasi-polynomial root finder, the qpmr package) on det T: each of the six
    rightmost roots of the collocation to 1e-10, and no root of its own to their right."""
    import qpmr

    model = CoupledModel.from_mode(PAPER_MODE) if n == 1 else _random_model(n, rank_one, seed)
    delay = 0.0008
    ours = coupled_rightmost_roots(model, delay, count=6)
    coefs, delays, w = _quasi_polynomial(model, delay)
    left = min(r.value.real for r in ours)
    region = (
        1.5 * left / w - 0.05,
        max(r.value.real for r in ours) / w + 0.2,
        -0.01,
        1.3 * max(abs(r.value.imag) for r in ours) / w + 0.2,
    )
    found, _ = qpmr.qpmr(coefs, delays, region=region, e=1e-10)
    found = found * w
    for r in ours:
        assert np.min(np.abs(found - r.value)) <= 1e-10 * abs(r.value)
    beyond = [f for f in found if f.real > left + 1e-9 * abs(f) and f.imag >= -1e-9 * abs(f)]
    assert len(beyond) <= sum(r.multiplicity for r in ours if r.value.real > left + 1e-9 * abs(r.value))


def test_the_onset_mode_is_the_mode_that_the_delayed_friction_drives():
    """Two uncoupled modes, the delayed friction on the first only (the paper's mode): the margin is the paper's
    (Table 1's first crossing), and the onset mode is all the first degree of freedom."""
    from squeal_delay.stability.coupled import onset_mode

    wn = PAPER_MODE.natural_frequency_rad_s
    n = PAPER_MODE.damping_rate_1_s
    model = CoupledModel(
        np.eye(2),
        np.diag([2 * n, 2 * n]),
        np.diag([wn**2, (1.7 * wn) ** 2]),
        np.diag([PAPER_MODE.coupling_per_s2, 0.0]),
    )
    result = analyse_coupled(model, 0.002)
    assert result.delay_margin_s == pytest.approx(analyse(PAPER_MODE, 0.002).crossings[0].delay_s, rel=1e-12)
    shape, share = onset_mode(result)
    assert share == pytest.approx([1.0, 0.0], abs=1e-12) and abs(shape[0]) == pytest.approx(1.0, rel=1e-12)
    assert shape[0].imag == 0.0 and shape[0].real > 0


def _hoffmann(damping: float, delayed_fraction: float):
    from squeal_delay.model.coupled import FrictionModel

    structure = np.array([[1.0e7, 2.0e6], [2.0e6, 1.3e7]])
    friction = np.array([[0.0, 0.0], [1.0e7, 0.0]])
    return FrictionModel(np.eye(2), damping * np.eye(2), structure, friction, delayed_fraction)


def test_the_cea_flutter_boundary_is_the_closed_form_one():
    """Undamped Hoffmann model: mu* = ((k11 - k22)^2 + 4 k12^2) / (4 k12 k) to 1e-10; past it the two modes have
    merged (equal frequencies, real parts of opposite sign)."""
    from squeal_delay.stability.coupled_charts import cea_roots, flutter_coefficient

    model = _hoffmann(0.0, 1.0)
    critical = ((1.0e7 - 1.3e7) ** 2 + 4 * 2.0e6**2) / (4 * 2.0e6 * 1.0e7)
    assert flutter_coefficient(model, 0.0, 1.0) == pytest.approx(critical, rel=1e-10)
    below, above = cea_roots(model, [0.9 * critical, 1.1 * critical], count=2)
    assert np.all(np.abs(below.real) < 1e-6 * np.abs(below)) and abs(below[0].imag - below[1].imag) > 1.0
    assert above[0].real > 0 and above[1].real < 0 and above[0].imag == pytest.approx(above[1].imag, rel=1e-9)


def test_the_friction_chart_counts_are_the_collocations():
    """Damped Hoffmann model, fully delayed friction: the chart's count in sample cells equals the collocation's;
    with no delayed part (beta = 0) the count does not change along tau."""
    from squeal_delay.stability.coupled_charts import friction_chart

    model = _hoffmann(20.0, 1.0)
    chart = friction_chart(model, 0.0, 0.6, 13, 0.002, 9)
    assert chart.counts.shape == (13, 9) and chart.curve_points and chart.flutter_coefficient is not None
    for i, j in ((2, 3), (6, 1), (6, 7), (10, 4), (12, 8)):
        mu, tau = float(chart.coefficients[i]), float(chart.delays_s[j])
        assert chart.counts[i, j] == coupled_unstable_count(model.at(mu), tau), (mu, tau)
    instant = friction_chart(_hoffmann(20.0, 0.0), 0.0, 0.6, 13, 0.002, 9)
    assert np.all(instant.counts == instant.counts[:, :1]) and not instant.curve_points


@pytest.mark.parametrize(
    "model",
    [
        _random_model(2, True, 0),
        _random_model(3, False, 1),
        _random_model(5, False, 3),
        CoupledModel(
            np.eye(2),
            2 * PAPER_MODE.damping_rate_1_s * np.eye(2),
            PAPER_MODE.natural_frequency_rad_s**2 * np.eye(2),
            PAPER_MODE.coupling_per_s2 * np.eye(2),
        ),
    ],
    ids=["n2", "n3", "n5_close_pair", "doublet"],
)
def test_the_sweep_route_finds_the_exact_routes_branches(model):
    """The second route (unit-circle eigenvalues over a frequency grid, for models past the exact method's size)
    gives the same branches: frequencies, first delays, multiplicities and tendencies. The n = 5 model has two
    crossings 2.5 rad/s apart, inside one interval of the uniform grid (a count of eigenvalues inside the circle
    missed them; each eigenvalue is tracked now)."""
    from squeal_delay.stability.coupled import crossing_branches

    exact = crossing_branches(model, "exact")
    sweep = crossing_branches(model, "sweep")
    assert len(sweep) == len(exact) and exact
    for a, b in zip(exact, sweep):
        assert b.omega_rad_s == pytest.approx(a.omega_rad_s, rel=1e-12)
        assert b.first_delay_s == pytest.approx(a.first_delay_s, rel=1e-10, abs=1e-15)
        assert (b.multiplicity, b.tendencies) == (a.multiplicity, a.tendencies)


def test_without_delayed_stiffness_only_the_2n_roots_are_listed():
    """D = 0 leaves the 2n roots of s^2 M + s C + K (closed form for diagonal matrices: -zeta omega +- i omega
    sqrt(1 - zeta^2)); the collocation's other eigenvalues are no roots and must not be listed (they were, with
    residuals near 1 and a made-up multiplicity)."""
    w = 2 * math.pi * np.array([1500.0, 2400.0])
    zeta = np.array([0.01, 0.02])
    model = CoupledModel(np.eye(2), np.diag(2 * zeta * w), np.diag(w**2), np.zeros((2, 2)))
    roots = coupled_rightmost_roots(model, 5e-4, 6)
    truth = sorted(-zeta * w + 1j * w * np.sqrt(1 - zeta**2), key=lambda s: -s.real)
    assert [r.multiplicity for r in roots] == [1, 1]
    for r, s in zip(roots, truth):
        assert abs(r.value - s) <= 1e-12 * abs(s) and r.residual < 1e-14


@pytest.mark.parametrize("n, rank_one, seed", [(2, True, 0), (3, False, 1), (4, True, 2)])
def test_the_reduced_collocation_is_the_full_one_less_its_differentiation_blocks_eigenvalues(n, rank_one, seed):
    """The full 2n (N + 1) collocation's eigenvalues are the reduced one's (2n + r N, r = rank D) and, 2n - r times
    over, those of the differentiation block (2 / tau) D[1:, 1:] alone: matched one to one, at a small N where
    every eigenvalue is well conditioned."""
    model, delay, order = _random_model(n, rank_one, seed), 4e-4, 8
    rank = 1 if rank_one else n
    reduced = coupled_collocation_reduced(model, delay, order)
    assert reduced.shape == (2 * n + rank * order,) * 2
    _, diff = chebyshev_differentiation(order)
    block = np.linalg.eigvals(2.0 / delay * diff[1:, 1:])
    expected = list(np.linalg.eigvals(reduced)) + list(np.repeat(block, 2 * n - rank))
    full = list(np.linalg.eigvals(coupled_collocation_matrix(model, delay, order)))
    assert len(full) == len(expected)
    scale = max(abs(e) for e in full)
    for e in sorted(expected, key=abs):  # each expected eigenvalue takes its nearest full one
        k = int(np.argmin([abs(f - e) for f in full]))
        assert abs(full.pop(k) - e) <= 1e-7 * scale, e


def test_the_reduced_collocation_without_delayed_stiffness_is_a0():
    """D = 0 delays nothing: the reduced collocation is the delay-free first-order matrix A0 itself."""
    model = CoupledModel(np.eye(2), np.diag([30.0, 40.0]), np.diag([9e7, 2e8]), np.zeros((2, 2)))
    np.testing.assert_array_equal(coupled_collocation_reduced(model, 1e-3, 40), model.first_order()[0])


@pytest.mark.parametrize("delay", [0.00196875, 0.0030625])
def test_a_mode_without_friction_has_its_one_root_at_every_delay(delay):
    """The paper's mode at mu = 0 (no delayed stiffness): the one root in Im s >= 0 is -c/2 + i sqrt(k - c^2/4)
    (m = 1). The full collocation's spurious eigenvalues sent Newton's method to an overflow at these delays,
    and the roots failed with LinAlgError ('SVD did not converge')."""
    c, k = 2 * PAPER_MODE.damping_rate_1_s, PAPER_MODE.natural_frequency_rad_s**2
    model = CoupledModel(np.eye(1), np.array([[c]]), np.array([[k]]), np.zeros((1, 1)))
    roots = coupled_rightmost_roots(model, delay, 6)
    truth = complex(-c / 2, math.sqrt(k - c * c / 4))
    assert len(roots) == 1 and roots[0].multiplicity == 1
    assert abs(roots[0].value - truth) <= 1e-12 * abs(truth)


def test_the_flutter_pair_is_the_coalesced_mode_of_the_closed_form():
    """Undamped Hoffmann model at mu*: the two modes merge at omega^2 = (k11 + k22) / 2 into one mode whose shape
    solves the first row, (k11 - omega^2) v1 + k12 v2 = 0 (friction enters the second row only): v = (k12,
    (k22 - k11) / 2) up to scale, shares 0.64 and 0.36."""
    from squeal_delay.stability.coupled_charts import flutter_coefficient, flutter_mode

    model = _hoffmann(0.0, 1.0)
    root, shape, share = flutter_mode(model, flutter_coefficient(model, 0.0, 1.0))
    assert root.imag == pytest.approx(math.sqrt((1.0e7 + 1.3e7) / 2), rel=1e-6)
    v = np.array([2.0e6, (1.3e7 - 1.0e7) / 2])
    v = v / np.linalg.norm(v)
    assert abs(abs(np.vdot(v, shape)) - 1.0) < 1e-5  # the same direction
    assert share == pytest.approx([0.64, 0.36], abs=1e-5)


def test_the_delayed_cea_picture_lists_roots_of_the_delay_equation():
    """At tau > 0 the CEA table's roots are roots of det T(s, tau) (residual of the independent one-mode check for
    n = 1: s^2 + 2 n s + omega^2 - k e^(-s tau)), and at tau = 0 the delay-free ones, rank 1 the rightmost."""
    from squeal_delay.model.coupled import FrictionModel
    from squeal_delay.stability.coupled_charts import cea_table

    w, n = 2 * math.pi * 1500.0, 0.005 * 2 * math.pi * 1500.0
    model = FrictionModel(np.eye(1), np.array([[2 * n]]), np.array([[w * w]]), np.array([[1.0e8]]))
    table = cea_table(model, [0.1, 0.3], (0.0, 2.9e-4), count=2)
    for mu, tau, rank, re, im in zip(
        *(table[k] for k in ("friction_coefficient", "delay_s", "rank", "real_1_s", "imag_rad_s"))
    ):
        if not np.isfinite(re):
            assert tau == 0.0 and rank == 2  # one root with Im s >= 0 without delay
            continue
        s = complex(re, im)
        value = s * s + 2 * n * s + w * w - mu * 1.0e8 * np.exp(-s * tau)
        assert abs(value) <= 1e-9 * (abs(s) ** 2 + w * w)
    zero = table["delay_s"] == 0
    assert table["real_1_s"][zero & (table["rank"] == 1)] == pytest.approx([-n, -n], rel=1e-12)


@pytest.mark.parametrize(
    "n, rank_one, seed",
    [(2, True, 0), pytest.param(3, False, 1, marks=pytest.mark.slow), pytest.param(3, True, 5, marks=pytest.mark.slow)],
)
def test_unstable_only_lists_exactly_the_roots_the_exact_count_has(n, rank_one, seed):
    """``unstable_only`` (a collocation of half the reach): at delays across the model's crossings, the roots it
    lists in Re s > 0, conjugates and multiplicity counted, are as many as the exact method counts; the first
    equals the rightmost root of the default collocation (twice the reach) to 1e-10."""
    model = _random_model(n, rank_one, seed)
    exact = analyse_coupled(model, 0.004)
    delays = np.linspace(2e-5, 0.004, 9)
    unstable_seen = 0
    for tau in delays:
        count = exact.unstable_count(float(tau))
        found = coupled_rightmost_roots(model, float(tau), count=4 * n, unstable_only=True)
        assert all(r.value.real > 0 for r in found)
        listed = sum(r.multiplicity * (1 if r.value.imag == 0 else 2) for r in found)
        assert listed == count, (tau, found)
        if count:
            unstable_seen += 1
            reference = coupled_rightmost_roots(model, float(tau), count=1)[0].value
            assert abs(found[0].value - reference) <= 1e-10 * abs(reference)
    assert 0 < unstable_seen < len(delays)  # the delays cover both verdicts
