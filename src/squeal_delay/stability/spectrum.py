"""Characteristic roots of Eq. (2) by an independent route: spectral collocation plus Newton.

This module knows nothing of the direct method; it is the second method that checks it.

Eq. (1) as a first-order system ``y' = A0 y(t) + A1 y(t - tau)`` with ``y = (x, x')``,
``A0 = [[0, 1], [-omega_n^2, -2 n]]`` and ``A1 = [[0, 0], [k_n, 0]]``, is a linear semigroup on the
history segments ``phi(theta), -tau <= theta <= 0``. Its infinitesimal generator,
``phi -> phi'`` with the domain condition ``phi'(0) = A0 phi(0) + A1 phi(-tau)``, has the
characteristic roots as eigenvalues. Collocating it at the N + 1 Chebyshev points
``theta_j = tau (cos(j pi / N) - 1) / 2`` (pseudospectral differentiation in the rows j >= 1, the
domain condition in the row j = 0) gives a 2 (N + 1) square matrix whose rightmost eigenvalues
converge spectrally to the rightmost roots (Breda, Maset and Vermiglio's method). Each eigenvalue
is then refined by Newton's method on F(s) = s^2 + 2 n s + omega_n^2 - k_n exp(-tau s).

Choice of N. Any root with Re s >= sigma satisfies |s^2 + 2 n s + omega_n^2| = |k_n| exp(-tau Re s)
<= |k_n| exp(-tau sigma), so |s| <= R(sigma) = n + sqrt(n^2 + omega_n^2 + |k_n| exp(-tau sigma)).
Resolving exp(s theta) over a segment of length tau for |s| <= R needs N to grow like tau R; the
solver chooses N from that bound for the band it reports and enlarges it until the band
Re s >= sigma_min of the returned roots is covered (see :func:`rightmost_roots`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeParameters, characteristic_derivative, characteristic_function, root_velocity

__all__ = [
    "MAX_COLLOCATION_POINTS",
    "MAX_ROOT_COUNT",
    "RefinedRoot",
    "chebyshev_differentiation",
    "collocation_matrix",
    "collocation_size",
    "newton_refine",
    "rightmost_roots",
    "unstable_root_count",
    "roots_right_of",
    "continue_root",
    "root_radius_bound",
]

#: The shortest nonzero delay the collocation takes (s); shorter ones lose every digit.
MIN_DELAY_S = 1e-9

#: Largest collocation size accepted. The dense eigenproblem is 2 (N + 1) square; its cost grows like N^3,
#: and at N = 1200 one solve takes about 6 s on a 2-core VM (3000 would take about 75 s, growing while the
#: solver enlarges N), so a request that needs more is refused with the delay that fits.
MAX_COLLOCATION_POINTS = 1200


#: The most roots :func:`rightmost_roots` is asked for. The k-th root pair lies near |Im s| = 2 pi k / tau,
#: so 200 roots fit the size limit at the paper's delays (0.1-30 ms); at shorter delays the roots lie
#: further left, their bound R(sigma) grows, and fewer fit (about 20 at 10 us): those are refused by the solver.
MAX_ROOT_COUNT = 200


def _solve_cost(size: float) -> str:
    """What a collocation of order ``size`` would need: memory of its matrix and the time of one solve."""
    square = 2.0 * size + 2.0
    return (
        f"a {square:.3g}-square eigenproblem, {8 * square**2 / 1e9:.3g} GB and about {6.0 * (size / 1200.0) ** 3:.2g} s"
    )


@dataclass(frozen=True)
class RefinedRoot:
    """A characteristic root after Newton refinement.

    Attributes
    ----------
    value:
        The root s, 1/s (complex).
    residual:
        Relative residual |F(s)| / (|s|^2 + 2 n |s| + omega_n^2 + |k_n exp(-tau s)|).
    """

    value: complex
    residual: float

    @property
    def real(self) -> float:
        """Growth rate Re s, 1/s."""
        return self.value.real

    @property
    def imag(self) -> float:
        """Im s, rad/s."""
        return self.value.imag

    @property
    def freq_hz(self) -> float:
        """|Im s| / (2 pi), Hz."""
        return abs(self.value.imag) / (2.0 * math.pi)


def chebyshev_differentiation(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points x_j = cos(j pi / N), j = 0..N, and the differentiation matrix on [-1, 1].

    Off-diagonal entries (c_i / c_j) (-1)^(i+j) / (x_i - x_j) with c_0 = c_N = 2 and c_j = 1 otherwise;
    each diagonal entry is minus the sum of its row's others, so constants differentiate to zero.
    """
    if order < 1:
        raise InputError(f"order must be >= 1, got {order}", parameter="order")
    j = np.arange(order + 1)
    x = np.cos(np.pi * j / order)
    c = np.ones(order + 1)
    c[0] = c[-1] = 2.0
    c = c * (-1.0) ** j
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(order + 1))
    D = D - np.diag(D.sum(axis=1))
    return x, D


def collocation_matrix(mode: ModeParameters, delay_s: float, order: int) -> np.ndarray:
    """The 2 (N + 1) square collocation of the infinitesimal generator of Eq. (1) (see module doc)."""
    if not delay_s > 0.0:
        raise InputError(f"delay_s must be > 0 for the collocation, got {delay_s!r}", parameter="delay_s")
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    a0 = np.array([[0.0, 1.0], [-wn2, -2.0 * n]])
    a1 = np.array([[0.0, 0.0], [mode.coupling_per_s2, 0.0]])
    _, D = chebyshev_differentiation(order)
    M = np.kron(D * (2.0 / delay_s), np.eye(2))
    M[0:2, :] = 0.0
    M[0:2, 0:2] = a0
    M[0:2, -2:] = a1
    return M


def root_radius_bound(mode: ModeParameters, delay_s: float, sigma_1_s: float = 0.0) -> float:
    """R(sigma): every root with Re s >= sigma has |s| <= R (1/s); see the module docstring."""
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    gain = abs(mode.coupling_per_s2) * math.exp(-delay_s * sigma_1_s)
    return n + math.sqrt(n * n + wn2 + gain)


def collocation_size(mode: ModeParameters, delay_s: float, radius_1_s: float) -> int:
    """Collocation order N resolving exp(s theta), |s| <= radius, on [-tau, 0]; grows like tau |s|.

    Raises ValueError past :data:`MAX_COLLOCATION_POINTS` (the dense eigenproblem has (2N + 2)^2 entries).
    """
    size = 1.2 * delay_s * radius_1_s + 24
    if not size <= MAX_COLLOCATION_POINTS:
        raise InputError(
            f"delay_s * |s| is too large for the dense collocation (it needs N = {size:.3g} > "
            f"{MAX_COLLOCATION_POINTS} points, {_solve_cost(size)}): use a delay of at "
            f"most {(MAX_COLLOCATION_POINTS - 24) / (1.2 * radius_1_s):.3g} s for this mode",
            parameter="delay_s",
        )
    return int(math.ceil(size))


def newton_refine(s0, mode: ModeParameters, delay_s: float, max_iter: int = 60) -> RefinedRoot:
    """Refine a root estimate s0 (1/s) by Newton's method on F(s, tau) of Eq. (2)."""
    s = complex(s0)
    for _ in range(max_iter):
        if not (math.isfinite(s.real) and math.isfinite(s.imag)):
            return RefinedRoot(s, math.inf)
        f = complex(characteristic_function(s, delay_s, mode))
        df = complex(characteristic_derivative(s, delay_s, mode))
        if df == 0:
            break
        step = f / df
        s -= step
        if abs(step) <= 4.0 * np.finfo(float).eps * max(abs(s), 1.0):
            break
    return RefinedRoot(s, _relative_residual(s, mode, delay_s))


def _relative_residual(s: complex, mode: ModeParameters, delay_s: float) -> float:
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    with np.errstate(over="ignore", invalid="ignore"):
        f = abs(complex(characteristic_function(s, delay_s, mode)))
    if not math.isfinite(f):
        return math.inf
    scale = abs(s) ** 2 + 2.0 * n * abs(s) + wn2 + abs(mode.coupling_per_s2 * np.exp(-delay_s * s))
    return float(f / scale)


def _delay_free_roots(mode: ModeParameters) -> list[RefinedRoot]:
    n = mode.damping_rate_1_s
    c = mode.natural_frequency_rad_s**2 - mode.coupling_per_s2
    disc = complex(n * n - c)
    r = np.sqrt(disc)
    # The larger-magnitude root first, the other by Vieta, to avoid cancellation.
    big = -n - r if abs(-n - r) >= abs(-n + r) else -n + r
    small = c / big if big != 0 else complex(0.0)
    return [RefinedRoot(complex(v), _relative_residual(complex(v), mode, 0.0)) for v in (big, small)]


def _sorted(roots: list[RefinedRoot]) -> list[RefinedRoot]:
    return sorted(roots, key=lambda r: (-r.real, -r.imag))


def _last_needed(found: list[RefinedRoot], count: int | None, right_of: float | None) -> float | None:
    """Re s of the leftmost root the caller needs, once it is among the roots ``found``: the ``count``-th from
    the right, or the rightmost one at or left of ``right_of``; None while it is not found yet."""
    if count is not None and len(found) >= count:
        return _sorted(found)[count - 1].real
    if right_of is not None:
        left = [r.real for r in found if r.real <= right_of]
        return max(left) if left else None
    return None


def _collocated_roots(
    mode: ModeParameters, delay_s: float, order: int, count: int | None = None, right_of: float | None = None
) -> list[RefinedRoot]:
    """The refined roots of one collocation of order ``order``, sorted: eigenvalues are refined from the right
    until the ``count`` rightmost roots are found, or (``right_of``) every root right of Re s = right_of and the
    next one to its left."""
    eig = scipy.linalg.eigvals(collocation_matrix(mode, delay_s, order), overwrite_a=True, check_finite=False)
    eig = eig[np.isfinite(eig)]
    eig = eig[np.argsort(-eig.real)]
    found: list[RefinedRoot] = []
    with np.errstate(over="ignore", invalid="ignore"):
        for e in eig:
            last = _last_needed(found, count, right_of)
            if last is not None and e.real < last - 1e-3 * max(abs(e), 1.0):
                break  # every later eigenvalue lies further left
            if e.imag < 0:
                continue  # conjugates come from the upper half-plane
            root = newton_refine(e, mode, delay_s)
            # Keep a root only if Newton converged near the eigenvalue it started from.
            if not (root.residual < 1e-10 and abs(root.value - e) <= 1e-3 * max(abs(e), 1.0) + 1e-6):
                continue
            value = root.value
            if abs(value.imag) <= 1e-12 * max(abs(value), 1.0):
                value = complex(value.real, 0.0)
            if any(abs(value - r.value) <= 1e-9 * max(abs(value), 1.0) for r in found):
                continue
            found.append(RefinedRoot(value, root.residual))
            if value.imag != 0.0:
                found.append(RefinedRoot(value.conjugate(), root.residual))
    return _sorted(found)


def rightmost_roots(
    mode: ModeParameters, delay_s: float, count: int = 6, progress: Callable[[int], None] | None = None
) -> list[RefinedRoot]:
    """The ``count`` rightmost characteristic roots of Eq. (2) at delay ``delay_s`` (s), refined.

    Conjugate pairs are both listed (upper one first); sorted by decreasing real part. For
    tau = 0 the two roots of the delay-free polynomial are returned.

    The collocation size starts from the bound R(0) (so every root in Re s > 0 is resolved) and grows
    until it also resolves R(sigma_min), sigma_min being the real part of the last returned root; thus
    no root with Re s >= sigma_min is missed. ``progress``, if given, is called with the collocation
    size N before each eigenvalue solve (for a command line's progress report).
    """
    if count < 1:
        raise InputError(f"count must be >= 1, got {count}", parameter="count", allowed=">= 1")
    delay_s = float(delay_s)
    if not (math.isfinite(delay_s) and delay_s >= 0.0):
        raise InputError(f"delay_s must be a finite number >= 0, got {delay_s!r}", parameter="delay_s")
    if delay_s == 0.0:
        return _sorted(_delay_free_roots(mode))[:count]
    if delay_s < MIN_DELAY_S:
        raise InputError(
            f"delay_s must be 0 or at least {MIN_DELAY_S:g} s, got {delay_s!r}: the collocation's entries grow "
            "like 1/delay and lose every digit below that",
            parameter="delay_s",
        )
    order = collocation_size(mode, delay_s, root_radius_bound(mode, delay_s, 0.0)) + int(math.ceil(1.5 * count))
    # The k-th root pair of a retarded equation lies near |Im s| = 2 pi k / tau, so ``count`` roots reach
    # |s| ~ pi count / tau: refuse at once what the enlarging loop below would refuse only after its solves.
    predicted = int(math.ceil(1.2 * math.pi * count + 24 + 1.5 * count))
    if predicted > MAX_COLLOCATION_POINTS:
        raise InputError(
            f"delay_s * |s| is too large for the dense collocation: {count} roots need N = {predicted} > "
            f"{MAX_COLLOCATION_POINTS} points ({_solve_cost(predicted)}); reduce the count to at most "
            f"{MAX_ROOT_COUNT}",
            parameter="count",
        )

    def refuse(order):
        return InputError(
            f"delay_s * |s| is too large for the dense collocation: {count} roots need N = {order} > "
            f"{MAX_COLLOCATION_POINTS} points ({_solve_cost(order)}); reduce the count (the far-left roots of a "
            "short delay need the largest collocations)",
            parameter="count",
        )

    def solve(order):
        if progress is not None:
            progress(order)
        return _collocated_roots(mode, delay_s, order, count)

    def last(roots):
        return roots[count - 1].real if len(roots) >= count else None

    roots = _until_resolved(mode, delay_s, order, int(math.ceil(1.5 * count)), solve, last, refuse)
    return roots[:count]


def _until_resolved(mode, delay_s, order, margin, solve, last, refuse) -> list[RefinedRoot]:
    """The roots of ``solve(order)`` once the collocation of that order resolves R(sigma), sigma being
    ``last(roots)``, the real part of the leftmost root the caller needs: the order grows by half while that root
    is not found yet (``last`` gives None), and to the size R(sigma) needs (plus ``margin``) while it does not
    resolve it. ``refuse(order)`` is the error past :data:`MAX_COLLOCATION_POINTS`."""
    while True:
        if order > MAX_COLLOCATION_POINTS:
            raise refuse(order)
        roots = solve(order)
        sigma = last(roots)
        if sigma is None:
            order = int(order * 1.5) + 8
            continue
        needed = collocation_size(mode, delay_s, root_radius_bound(mode, delay_s, min(sigma, 0.0)))
        if needed <= order:
            return roots
        order = needed + margin


def roots_right_of(mode: ModeParameters, delay_s: float, sigma_1_s: float = 0.0) -> list[RefinedRoot]:
    """Every characteristic root with Re s > sigma_1_s, and after them the next root to the left.

    So the list is never empty and its first entry is the rightmost root (a delay-free equation, tau = 0, has
    two roots only: if both lie right of sigma_1_s, no root follows them). For sigma_1_s >= 0 all the roots
    sought lie in |s| <= R(0), which the collocation resolves, so none is missed; and as in
    :func:`rightmost_roots` the collocation grows until it resolves R(sigma) down to the last root listed.

    One eigenvalue solve per collocation size: the roots are refined from the right until the first one at or
    left of sigma_1_s is found.
    """
    delay_s = float(delay_s)
    if not delay_s >= MIN_DELAY_S:  # tau = 0 (two roots), or a delay that rightmost_roots refuses by name
        roots = rightmost_roots(mode, delay_s, 2)
    else:

        def refuse(order):
            return InputError(
                f"delay_s * |s| is too large for the dense collocation: the roots right of Re s = {sigma_1_s:g} "
                f"need N = {order} > {MAX_COLLOCATION_POINTS} points ({_solve_cost(order)})",
                parameter="delay_s",
            )

        def last(roots):
            return next((r.real for r in roots if r.real <= sigma_1_s), None)

        order = collocation_size(mode, delay_s, root_radius_bound(mode, delay_s, 0.0)) + 3
        solve = lambda n: _collocated_roots(mode, delay_s, n, right_of=sigma_1_s)  # noqa: E731
        roots = _until_resolved(mode, delay_s, order, 3, solve, last, refuse)
    return [r for r in roots if r.real > sigma_1_s] + [r for r in roots if r.real <= sigma_1_s][:1]


def unstable_root_count(mode: ModeParameters, delay_s: float, tol_1_s: float = 0.0) -> int:
    """Number of characteristic roots with Re s > tol_1_s, from the collocation (an independent count)."""
    return sum(r.real > tol_1_s for r in roots_right_of(mode, delay_s, tol_1_s))


def continue_root(mode: ModeParameters, s0: complex, delays_s) -> list[RefinedRoot]:
    """Follow one characteristic root along a sequence of delays (s), by predictor-corrector continuation.

    The root at ``delays_s[0]`` is refined from ``s0``; each next one is predicted with the root velocity
    ds/dtau of Eq. (4) and corrected by Newton's method. A step whose correction moves the root by more
    than a tenth of its distance to the prediction's start is refused (ValueError): the steps are too
    coarse to be sure the same root is followed.
    """
    delays = np.asarray(delays_s, dtype=float)
    if delays.ndim != 1 or len(delays) == 0 or np.any(np.diff(delays) <= 0):
        raise InputError("delays_s must be a non-empty increasing sequence", parameter="delays_s")
    roots = [newton_refine(s0, mode, float(delays[0]))]
    for prev, tau in zip(delays[:-1], delays[1:]):
        s_prev = roots[-1].value
        step = complex(root_velocity(s_prev, float(prev), mode)) * (tau - prev)
        root = newton_refine(s_prev + step, mode, float(tau))
        if abs(root.value - (s_prev + step)) > 0.1 * abs(step) + 1e-9 * abs(s_prev):
            raise InputError(
                f"continuation step to tau = {tau!r} s is too coarse to follow the root reliably", parameter="delays_s"
            )
        roots.append(root)
    return roots
