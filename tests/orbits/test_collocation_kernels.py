"""The compiled collocation core (squeal_delay.orbits.collocation_kernels) against independent references: the
residual and Jacobian against the dense-matrix assembly of collocation._residual and against finite differences;
the switching times and the remeshing against polynomials with known roots and values; the monodromy operator
of a constant-coefficient problem against exp(s T) of its characteristic roots from the spectral method
(squeal_delay.stability.spectrum); and a solved orbit against the residual it must zero.
"""

import math

import numpy as np
import pytest

from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.orbits import collocation_kernels as K
from squeal_delay.orbits.collocation import (
    DEGREE,
    INTERVALS,
    _breaks,
    _crossings,
    _kernel_basis,
    _Mesh,
    _mesh_through,
    _residual,
    _residual_size,
    _solve,
    _State,
)
from squeal_delay.orbits.floquet import _monodromy
from squeal_delay.orbits.guesses import _df_guesses, _start
from squeal_delay.orbits.points import _extremes, _open_fraction, _Scale
from squeal_delay.simulation.inputs import ContactSeparation
from squeal_delay.stability.spectrum import rightmost_roots

ZETA = 0.005


def _mesh(intervals=INTERVALS, seed=None):
    """A mesh of uneven intervals (so that every interval has its own length)."""
    if seed is None:
        return _Mesh(np.linspace(0.0, 1.0, intervals + 1))
    gaps = np.random.default_rng(seed).uniform(0.5, 1.5, intervals)
    return _Mesh(np.concatenate([[0.0], np.cumsum(gaps) / gaps.sum()]))


def _state(mesh, w_of, v_of, period=6.4, eps=0.4, delay=2.1, coupling=0.3):
    u = mesh.nodes
    return _State(mesh, w_of(u), v_of(u), period, eps, delay, coupling)


def _periodic_state(mesh, **scalars):
    return _state(
        mesh,
        lambda u: np.cos(2 * np.pi * u) + 0.2 * np.sin(4 * np.pi * u),
        lambda u: -2 * np.pi * np.sin(2 * np.pi * u),
        **scalars,
    )


def _assemble(s, free, jacobian=True):
    n = s.mesh.size
    A = np.empty((2 * n + 2, 2 * n + len(free)))
    r = np.empty(2 * n + 2)
    basis = _kernel_basis(s.mesh.degree)
    which = np.array(free, dtype=np.int64)
    K.assemble(_breaks(s.mesh), s.mesh.degree, *basis, s.w, s.v, s.scalars(), ZETA, which, jacobian, A, r)
    return r, A


@pytest.mark.parametrize("seed", [None, 1, 2])
@pytest.mark.parametrize("eps", [0.4, 5.0])  # contact opening on part of the period, and closed throughout
def test_residual_and_jacobian_equal_the_dense_assembly(seed, eps):
    s = _periodic_state(_mesh(seed=seed), eps=eps)
    r0, J0 = _residual(s, ZETA)
    r1, A = _assemble(s, (0, 1, 2, 3))
    np.testing.assert_allclose(r1, r0, rtol=0, atol=1e-11 * np.max(np.abs(r0)))
    np.testing.assert_allclose(A, J0, rtol=0, atol=1e-11 * np.max(np.abs(J0)))


def test_residual_without_jacobian_leaves_the_matrix_alone():
    s = _periodic_state(_mesh(seed=3))
    n = s.mesh.size
    A = np.full((2 * n + 2, 2 * n + 2), 7.0)
    r = np.empty(2 * n + 2)
    basis = _kernel_basis(DEGREE)
    K.assemble(_breaks(s.mesh), DEGREE, *basis, s.w, s.v, s.scalars(), ZETA, np.array([0, 1]), False, A, r)
    np.testing.assert_allclose(r, _residual(s, ZETA, jacobian=False)[0], rtol=0, atol=1e-10)
    assert np.all(A == 7.0)


def test_jacobian_columns_are_the_residuals_derivatives():
    """Central differences of the compiled residual in every unknown (where no contact switches nearby)."""
    s = _periodic_state(_mesh(seed=4))
    n = s.mesh.size
    _, A = _assemble(s, (0, 1, 2, 3))
    h = 1e-6
    rng = np.random.default_rng(5)
    for col in list(rng.choice(2 * n, 12, replace=False)) + [2 * n, 2 * n + 1, 2 * n + 2, 2 * n + 3]:
        plus, minus = (_shifted(s, col, d) for d in (h, -h))
        fd = (_assemble(plus, (0,), False)[0] - _assemble(minus, (0,), False)[0]) / (2 * h)
        np.testing.assert_allclose(A[:, col], fd, rtol=0, atol=2e-6 * max(1.0, np.max(np.abs(A[:, col]))))


def _shifted(s, col, d):
    n = s.mesh.size
    w, v, sc = s.w.copy(), s.v.copy(), s.scalars()
    if col < n:
        w[col] += d
    elif col < 2 * n:
        v[col - n] += d
    else:
        sc[col - 2 * n] += d
    return _State(s.mesh, w, v, *sc)


@pytest.mark.parametrize("level", [0.0, -0.01, 0.2])
def test_crossings_of_a_quadratic_are_its_roots(level):
    """w(u) = (u - 0.3)(u - 0.7) is periodic and continuous, and exact on every mesh of degree >= 2."""
    s = _state(_mesh(seed=6), lambda u: (u - 0.3) * (u - 0.7), np.zeros_like)
    disc = math.sqrt(1.0 - 4.0 * (0.21 - level))
    expected = [(1 - disc) / 2, (1 + disc) / 2]
    np.testing.assert_allclose(_crossings(s, level), expected, rtol=0, atol=1e-14)


@pytest.mark.parametrize("eps", [0.0, 0.01])
def test_open_fraction_of_a_quadratic_is_the_span_between_its_roots(eps):
    """w(u) = (u - 0.3)(u - 0.7) < -eps between its roots, sqrt(1 - 4 (0.21 + eps)) apart."""
    s = _state(_mesh(seed=6), lambda u: (u - 0.3) * (u - 0.7), np.zeros_like, eps=eps)
    assert _open_fraction(s) == pytest.approx(math.sqrt(1.0 - 4.0 * (0.21 + eps)), abs=1e-14)


def test_residual_size_is_the_largest_dense_residual():
    s = _periodic_state(_mesh(seed=11))
    assert _residual_size(s, ZETA) == pytest.approx(np.max(np.abs(_residual(s, ZETA, jacobian=False)[0])), rel=1e-12)


def test_crossings_of_a_level_never_reached_are_none():
    s = _state(_mesh(seed=6), lambda u: (u - 0.3) * (u - 0.7), np.zeros_like)
    assert len(_crossings(s, -0.5)) == 0


def test_extremes_of_a_cubic_are_its_turning_point_and_its_kink():
    """w(u) = u - u^3 on [0, 1), continued periodically: its largest value 2 / (3 sqrt 3) at u = 1 / sqrt 3, its
    smallest 0 at the kink u = 0 (w_u jumps from -2 to 1 there)."""
    s = _state(_mesh(seed=10), lambda u: u - u**3, np.zeros_like)
    hi, lo = _extremes(s)
    assert hi == pytest.approx(2 / (3 * math.sqrt(3)), abs=1e-15)
    assert lo == pytest.approx(0.0, abs=1e-15)


def test_remesh_keeps_a_polynomial_of_the_degree():
    old, new = _mesh(seed=7), _mesh(17, seed=8)
    # degree 6 = DEGREE, and equal at 0 and 1 (the last interval ends on node 0)
    poly = np.polynomial.Polynomial([0, 1, -1]) * np.polynomial.Polynomial([1.0, -2.0, 0.5, 3.0, -1.5]) + 0.3
    out = K.remesh(_breaks(old), DEGREE, _kernel_basis(DEGREE), poly(old.nodes), _breaks(new))
    np.testing.assert_allclose(out, poly(new.nodes), rtol=0, atol=1e-13)


def test_mesh_through_points_splits_the_gaps_by_their_share():
    mesh, counts = _mesh_through(np.array([0.0, 0.25]), 12, DEGREE)
    assert list(counts) == [3, 9]  # round(0.25 * 12), round(0.75 * 12)
    np.testing.assert_allclose(mesh.breaks, np.concatenate([np.arange(3) / 12, 0.25 + 0.75 * np.arange(9) / 9, [1]]))
    moved, kept = _mesh_through(np.array([0.0, 0.4]), 12, DEGREE, counts)  # counts kept: as many gaps
    assert list(kept) == [3, 9] and len(moved.breaks) == 13 and moved.breaks[3] == 0.4


def test_monodromy_of_a_closed_contact_is_exp_of_the_characteristic_roots():
    """With the contact closed all period (eps above every |w|), the variational equation is the linear delay
    equation of Eq. (2): its Floquet multipliers over any period T are exp(s T) of the characteristic roots s."""
    mode = ModeParameters(1500.0, ZETA, 0.3 * (2 * np.pi * 1500.0) ** 2)
    wn = mode.natural_frequency_rad_s
    delay_s, period_s = 2.0e-4, 1.0 / 1400.0
    s = _periodic_state(_mesh(seed=9), period=wn * period_s, eps=10.0, delay=wn * delay_s, coupling=0.3)
    U, _ = _monodromy(s, ZETA)
    mu = np.linalg.eigvals(U)
    mu = mu[np.argsort(-np.abs(mu))][:3]  # a complex pair and a real one, then a pair far below
    roots = [r.value for r in rightmost_roots(mode, delay_s, 6)]
    expected = np.exp(np.array(roots) * period_s)
    expected = expected[np.argsort(-np.abs(expected))][:3]
    assert abs(expected[2]) > 10 * np.max(np.abs(np.sort(np.abs(np.linalg.eigvals(U)))[::-1][3]))
    np.testing.assert_allclose(np.sort_complex(mu), np.sort_complex(expected), rtol=1e-8)


def test_solved_orbit_zeroes_the_dense_residual():
    """The compiled solve's orbit, put back into the dense-matrix residual: every equation met."""
    scale = _Scale.of(PAPER_MODE, ContactSeparation(50.0, 0.3, 0.1))
    tau, k = scale.omega_n * 3e-4, scale.k
    ((period, eps),) = _df_guesses(scale.zeta, k, tau)
    s = _solve(_start(period, eps, tau, k), scale.zeta, ("period", "eps"))
    r, _ = _residual(s, scale.zeta, jacobian=False)
    assert np.max(np.abs(r)) < 1e-9
    assert s.mesh.intervals >= INTERVALS and s.eps > 0


def test_a_singular_or_diverging_start_is_an_orbit_solve_error():
    from squeal_delay.errors import OrbitSolveError

    s = _periodic_state(_mesh(), eps=0.4)
    bad = _State(s.mesh, s.w * np.nan, s.v, s.period, s.eps, s.delay, s.coupling)
    with pytest.raises(OrbitSolveError, match="finite"):
        _solve(bad, ZETA, ("period", "eps"))
    with pytest.raises(ValueError, match="square"):
        _solve(s, ZETA, ("period",))
