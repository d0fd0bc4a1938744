"""Characteristic roots of a coupled model at one delay, by an independent route: spectral collocation of the
n-DOF delay equation, then Newton's method on the characteristic matrix.

This module knows nothing of the exact method (:mod:`squeal_delay.stability.coupled`); it is the second method
that checks it, and the generalization of :mod:`squeal_delay.stability.spectrum` to n degrees of freedom.

The model as a first-order system ``y' = A0 y(t) + A1 y(t - tau)``, y = (x, x') in R^2n
(:meth:`squeal_delay.model.coupled.CoupledModel.first_order`), is collocated at the N + 1 Chebyshev points of
[-tau, 0] (Breda, Maset and Vermiglio's method): a 2n (N + 1) square matrix whose rightmost eigenvalues converge
spectrally to the rightmost roots. Each is refined by Newton's method on the bordered system
``T(s, tau) v = 0, c^H v = 1`` (least-squares steps, which converge at a semisimple multiple root too), and
eigenvalues that refine to one root are counted as its multiplicity.

Only rank(A1) = rank(M^-1 D) = r of the 2n state components are delayed, so the eigenproblem is solved on the
reduced collocation (:func:`coupled_collocation_reduced`): the 2n states at theta = 0 and the r delayed
combinations V^T y at the other N points, 2n + r N unknowns. Its eigenvalues are those of the full matrix but for
the eigenvalues of the differentiation block alone, which the full matrix has 2n - r times over and which are no
roots of the model (a 4-DOF model with one contact: 8 + N unknowns, not 8 (N + 1)).

Choice of N. A root with Re s >= sigma and null vector v has ``s^2 v = -M^-1 (s C + K - exp(-s tau) D) v``, so
``|s|^2 <= a |s| + b + c exp(-tau sigma)`` with a, b, c the 2-norms of M^-1 C, M^-1 K and M^-1 D: |s| is at most
``R = (a + sqrt(a^2 + 4 (b + c exp(-tau sigma)))) / 2``. N grows like tau R.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from squeal_delay.errors import InputError
from squeal_delay.model.coupled import CoupledModel
from squeal_delay.stability.spectrum import chebyshev_differentiation

__all__ = [
    "MAX_COUPLED_COLLOCATION",
    "ROOT_RESIDUAL",
    "CoupledRoot",
    "collocation_order",
    "coupled_collocation_matrix",
    "coupled_collocation_reduced",
    "coupled_rightmost_roots",
    "coupled_unstable_count",
    "root_radius",
]

#: The largest residual (smallest singular value of T(s, tau) relative to its terms) of a root reported: a
#: converged root has about 1e-16.
ROOT_RESIDUAL = 1e-9

#: The largest collocation matrix side, 2n (N + 1) (a dense eigenproblem of this size takes seconds).
MAX_COUPLED_COLLOCATION = 3000


@dataclass(frozen=True)
class CoupledRoot:
    """A characteristic root s (1/s), its multiplicity and its residual: the smallest singular value of T(s, tau)
    relative to the size of its terms."""

    value: complex
    multiplicity: int
    residual: float

    @property
    def freq_hz(self) -> float:
        """|Im s| / (2 pi), Hz."""
        return abs(self.value.imag) / (2.0 * math.pi)


def root_radius(model: CoupledModel, delay_s: float, sigma_1_s: float = 0.0) -> float:
    """R(sigma): every root with Re s >= sigma has |s| <= R (1/s); :meth:`CoupledModel.root_radius_rad_s`."""
    return model.root_radius_rad_s(delay_s, sigma_1_s)


def collocation_order(model: CoupledModel, delay_s: float, radius_1_s: float) -> int:
    """N resolving exp(s theta), |s| <= radius, on [-tau, 0]."""
    order = int(math.ceil(1.2 * delay_s * radius_1_s + 24))
    if 2 * model.dof * (order + 1) > MAX_COUPLED_COLLOCATION:
        raise InputError(
            f"delay_s = {delay_s:g} s is too long for the dense collocation of this {model.dof}-DOF model (it needs "
            f"{2 * model.dof * (order + 1)} unknowns, at most {MAX_COUPLED_COLLOCATION}): use a shorter delay",
            parameter="delay_s",
        )
    return order


def coupled_collocation_matrix(model: CoupledModel, delay_s: float, order: int) -> np.ndarray:
    """The 2n (N + 1) square collocation of the model's infinitesimal generator (module doc)."""
    if not delay_s > 0.0:
        raise InputError(f"delay_s must be > 0 for the collocation, got {delay_s!r}", parameter="delay_s")
    a0, a1 = model.first_order()
    q = a0.shape[0]
    _, diff = chebyshev_differentiation(order)
    out = np.kron(diff * (2.0 / delay_s), np.eye(q))
    out[:q, :] = 0.0
    out[:q, :q] = a0
    out[:q, -q:] = a1
    return out


def coupled_collocation_reduced(model: CoupledModel, delay_s: float, order: int) -> np.ndarray:
    """The collocation of :func:`coupled_collocation_matrix` on the delayed combinations only (module doc).

    With A1 = U V^T (U, V of 2n x r, r = rank A1 from its singular values), the unknowns are y(0) (2n) and
    w_j = V^T y(theta_j) at the Chebyshev points j = 1..N (r each): ``w_j' = V^T y'`` collocated, and
    ``y'(0) = A0 y(0) + U w_N``. A square matrix of side 2n + r N whose eigenvalues are the full collocation's but
    for the spurious eigenvalues of its differentiation block (their 2n - r copies); for D = 0 it is A0."""
    if not delay_s > 0.0:
        raise InputError(f"delay_s must be > 0 for the collocation, got {delay_s!r}", parameter="delay_s")
    a0, a1 = model.first_order()
    q = a0.shape[0]
    u, sv, vt = np.linalg.svd(a1)
    rank = int(np.sum(sv > sv[0] * q * np.finfo(float).eps)) if sv[0] > 0.0 else 0
    _, diff = chebyshev_differentiation(order)
    diff = diff * (2.0 / delay_s)
    out = np.zeros((q + rank * order, q + rank * order))
    out[:q, :q] = a0
    if rank:
        out[:q, q + rank * (order - 1) :] = u[:, :rank] * sv[:rank]
        out[q:, :q] = np.kron(diff[1:, :1], vt[:rank])
        out[q:, q:] = np.kron(diff[1:, 1:], np.eye(rank))
    return out


def _residual(model: CoupledModel, s: complex, delay_s: float) -> float:
    with np.errstate(over="ignore", invalid="ignore"):
        t = model.characteristic_matrix(s, delay_s)
        if not np.all(np.isfinite(t)):
            return math.inf
        return float(np.linalg.svd(t, compute_uv=False)[-1] / model.term_scale(s, delay_s))


def _refine(model: CoupledModel, s0: complex, delay_s: float, iterations: int = 40) -> complex:
    """A root near s0, by Newton's method on the bordered system (least-squares steps)."""
    s = complex(s0)
    with np.errstate(over="ignore", invalid="ignore"):
        t = model.characteristic_matrix(s, delay_s)
    if not np.all(np.isfinite(t)):
        return complex(math.nan, math.nan)
    _, _, vh = np.linalg.svd(t)
    v = vh[-1].conj()
    c = v / np.vdot(v, v)
    n = model.dof
    with np.errstate(over="ignore", invalid="ignore"):
        for k in range(iterations):
            if k:  # T(s0) is the one above
                t = model.characteristic_matrix(s, delay_s)
            jac = np.zeros((n + 1, n + 1), dtype=complex)
            jac[:n, :n] = t
            jac[:n, n] = model.derivative_s(s, delay_s) @ v
            jac[n, :n] = c.conj()
            r = np.concatenate([t @ v, [np.vdot(c, v) - 1.0]])
            if not (np.all(np.isfinite(jac)) and np.all(np.isfinite(r))):
                return complex(math.nan, math.nan)  # exp(-s tau) overflowed: s went far from any root
            step = np.linalg.lstsq(jac, -r, rcond=None)[0]
            v = v + step[:n]
            s += step[n]
            if not (math.isfinite(s.real) and math.isfinite(s.imag)):
                return s
            if abs(step[n]) <= 4e-16 * max(abs(s), 1.0):
                break
    return s


def _collocated(model: CoupledModel, delay_s: float, order: int) -> np.ndarray:
    eig = scipy.linalg.eigvals(coupled_collocation_reduced(model, delay_s, order), overwrite_a=True, check_finite=False)
    eig = eig[np.isfinite(eig)]
    return eig[np.argsort(-eig.real, kind="stable")]


def coupled_unstable_count(model: CoupledModel, delay_s: float) -> int:
    """Roots in Re s > 0 at ``delay_s`` (s), counted with multiplicity from the collocation eigenvalues.

    N covers every root in Re s >= 0 (module doc) and is raised by half until the count holds.
    """
    radius = root_radius(model, delay_s)
    order = collocation_order(model, delay_s, radius)
    tol = 1e-9 * radius
    counts = []
    for k in range(4):
        eig = _collocated(model, delay_s, int(order * 1.5**k))
        counts.append(int(np.sum(eig.real > tol)))
        if len(counts) >= 2 and counts[-1] == counts[-2]:
            return counts[-1]
    return counts[-1]


def coupled_rightmost_roots(
    model: CoupledModel, delay_s: float, count: int = 6, *, unstable_only: bool = False
) -> list[CoupledRoot]:
    """The ``count`` rightmost roots with Im s >= 0 at ``delay_s`` (s), rightmost first, each refined, with its
    multiplicity and residual (module doc).

    Fewer are returned where fewer are found: a collocation eigenvalue that does not refine to a root (residual
    above :data:`ROOT_RESIDUAL`) ends the list, so that every root listed is a root and no root lies between two
    listed ones. A model with D = 0 has only its 2n roots.

    ``unstable_only`` lists the roots in Re s > 0 only (at most ``count``; none if the model is stable there).
    They lie within R(0) (module doc), which a collocation of half the default reach resolves; the default
    resolves twice R(0), so that the rightmost roots left of the axis are resolved too."""
    if delay_s == 0.0:
        from squeal_delay.stability.coupled import delay_free_roots

        eig = delay_free_roots(model)
        eig = eig[np.argsort(-eig.real, kind="stable")]
    else:
        reach = (1.0 if unstable_only else 2.0) * root_radius(model, delay_s)
        eig = _collocated(model, delay_s, collocation_order(model, delay_s, reach))
    found: list[list] = []  # [root, multiplicity]
    for e in eig:
        if e.imag < -1e-9 * max(abs(e), 1.0):
            continue
        if unstable_only and e.real < -1e-3 * max(abs(e), 1.0):
            break  # this and every later eigenvalue lie left of the axis, further than Newton moves a root
        s = _refine(model, e, delay_s) if delay_s > 0 else complex(e)
        if not (math.isfinite(s.real) and math.isfinite(s.imag)) or abs(s - e) > 1e-3 * max(abs(e), 1.0) + 1e-6:
            continue
        if unstable_only and s.real <= 0.0:
            continue
        if abs(s.imag) <= 1e-12 * max(abs(s), 1.0):
            s = complex(s.real, 0.0)
        if _residual(model, s, delay_s) > ROOT_RESIDUAL:
            # not a root (a spurious eigenvalue of the collocation, as when D = 0 leaves only 2n roots), or one
            # Newton cannot settle: the list ends here, since beyond it the order "rightmost first" is not vouched for
            break
        same = next((f for f in found if abs(f[0] - s) <= 1e-7 * max(abs(s), 1.0)), None)
        if same is not None:
            same[1] += 1
            continue
        if len(found) >= count and s.real < min(f[0].real for f in found):
            break
        found.append([s, 1])
    # real parts that agree to Newton's accuracy are a tie (the 2n roots of a model with D = 0 can share theirs),
    # which the higher frequency leads, whatever the last bits of the two
    scale = max((abs(f[0]) for f in found), default=1.0)
    found.sort(key=lambda f: (-round(f[0].real / scale, 12), -f[0].imag))
    return [CoupledRoot(s, m, _residual(model, s, delay_s)) for s, m in found[:count]]
