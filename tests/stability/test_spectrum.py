"""The independent root finder: collocation + Newton, against closed forms."""

import math

import numpy as np
import pytest
from scipy.special import lambertw

from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.stability.spectrum import (
    MAX_COLLOCATION_POINTS,
    chebyshev_differentiation,
    collocation_matrix,
    rightmost_roots,
    root_radius_bound,
    roots_right_of,
    unstable_root_count,
)


def lambert_roots(mode, tau, branches=40):
    """Closed form for critical damping (n = omega_n): (s + n)^2 = k_n exp(-tau s) gives
    s = -n + (2/tau) W_k(+-(tau/2) sqrt(k_n) exp(n tau / 2)) over all branches k of Lambert's W."""
    n = mode.damping_rate_1_s
    z = 0.5 * tau * np.sqrt(complex(mode.coupling_per_s2)) * math.exp(0.5 * n * tau)
    out = []
    for sign in (1, -1):
        for k in range(-branches, branches + 1):
            out.append(-n + (2 / tau) * complex(lambertw(sign * z, k)))
    unique = []
    for r in sorted(out, key=lambda r: (-r.real, -r.imag)):
        if all(abs(r - u) > 1e-9 * abs(r) for u in unique):
            unique.append(r)
    return unique


@pytest.mark.parametrize("coupling", [3e7, -3e7, 2e8])
@pytest.mark.parametrize("tau", [2e-4, 1e-3, 4e-3])
def test_rightmost_roots_match_lambert_w(coupling, tau):
    mode = ModeParameters(1500.0, 1.0, coupling)
    expected = lambert_roots(mode, tau)[:10]
    got = [r.value for r in rightmost_roots(mode, tau, 10)]
    # Conjugate pairs may come in either order between the two lists: compare as sets.
    for r in got:
        assert min(abs(r - e) for e in expected) <= 1e-9 * max(abs(r), 1.0)
    assert len(got) == len(expected)


@pytest.mark.parametrize("coupling", [3e7, -3e7, 2e8, 9e8])
@pytest.mark.parametrize("tau", [2e-4, 1e-3, 4e-3])
@pytest.mark.parametrize("sigma_tau", [0.0, -0.5, -1.5])
def test_roots_right_of_match_lambert_w(coupling, tau, sigma_tau):
    """Every closed-form root right of Re s = sigma, then the next one to the left, and no other (sigma in
    units of 1/tau: the roots of a long delay crowd towards the axis)."""
    mode = ModeParameters(1500.0, 1.0, coupling)
    sigma = sigma_tau / tau
    expected = lambert_roots(mode, tau, branches=80)
    right = [e for e in expected if e.real > sigma]
    following = max((e for e in expected if e.real <= sigma), key=lambda e: e.real)
    got = [r.value for r in roots_right_of(mode, tau, sigma)]
    assert len(got) == len(right) + 1
    for r in got[:-1]:
        assert min(abs(r - e) for e in right) <= 1e-9 * max(abs(r), 1.0)
    assert abs(got[-1].real - following.real) <= 1e-9 * abs(following)
    assert unstable_root_count(mode, tau, sigma) == len(right)


def test_roots_right_of_a_delay_free_mode_lists_both_roots():
    """tau = 0 leaves the two roots of s^2 + 2 n s + omega_n^2 - k_n = 0: both right of a line far enough left,
    then none follows them."""
    mode = ModeParameters(1500.0, 0.01, 3e7)
    n, c = mode.damping_rate_1_s, mode.natural_frequency_rad_s**2 - mode.coupling_per_s2
    pair = np.roots([1.0, 2.0 * n, c])
    assert [r.value for r in roots_right_of(mode, 0.0, -1e3)] == pytest.approx(sorted(pair, key=lambda r: -r.imag))
    assert unstable_root_count(mode, 0.0, -1e3) == 2
    assert unstable_root_count(mode, 0.0) == 0
    assert len(roots_right_of(mode, 0.0)) == 1


def test_differentiation_matrix_is_exact_for_polynomials():
    x, D = chebyshev_differentiation(12)
    for degree in range(13):
        np.testing.assert_allclose(D @ x**degree, degree * x ** max(degree - 1, 0) * (degree > 0), atol=1e-11)


def test_collocation_eigenvalues_converge_to_refined_roots():
    tau = 0.0034
    refined = [r.value for r in rightmost_roots(PAPER_MODE, tau, 4)]
    eig = np.linalg.eigvals(collocation_matrix(PAPER_MODE, tau, 60))
    for r in refined:
        assert np.min(np.abs(eig - r)) < 1e-7 * abs(r)


def test_roots_do_not_depend_on_the_size_bound():
    """More points than the bound asks for change nothing: the band is resolved."""
    from squeal_delay.stability import spectrum

    base = [r.value for r in rightmost_roots(PAPER_MODE, 0.0025, 8)]
    original = spectrum.collocation_size
    try:
        spectrum.collocation_size = lambda mode, delay, radius: 3 * original(mode, delay, radius)
        bigger = [r.value for r in rightmost_roots(PAPER_MODE, 0.0025, 8)]
    finally:
        spectrum.collocation_size = original
    np.testing.assert_allclose(base, bigger, rtol=1e-12)


def test_unstable_roots_lie_inside_the_radius_bound():
    for tau in (3e-4, 1.5e-3, 3.3e-3):
        for r in rightmost_roots(PAPER_MODE, tau, 12):
            if r.real > 0:
                assert abs(r.value) <= root_radius_bound(PAPER_MODE, tau, 0.0)


def test_zero_delay_gives_the_polynomial_roots():
    roots = [r.value for r in rightmost_roots(PAPER_MODE, 0.0, 2)]
    expected = np.roots([1, 2 * PAPER_MODE.damping_rate_1_s, PAPER_MODE.natural_frequency_rad_s**2 - 3e7])
    np.testing.assert_allclose(sorted(roots, key=lambda z: z.imag), sorted(expected, key=lambda z: z.imag), rtol=1e-14)


def test_residuals_are_at_rounding_level():
    assert all(r.residual < 1e-14 for r in rightmost_roots(PAPER_MODE, 0.0005, 10))


def test_too_large_a_problem_is_refused_clearly():
    with pytest.raises(ValueError, match=str(MAX_COLLOCATION_POINTS)):
        rightmost_roots(PAPER_MODE, 1.0, 2)


@pytest.mark.parametrize("bad", [-1e-3, float("nan")])
def test_bad_delay(bad):
    with pytest.raises(ValueError, match="delay_s"):
        rightmost_roots(PAPER_MODE, bad, 2)
