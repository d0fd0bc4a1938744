"""Squeal limit cycles as periodic orbits of the contact-separation model (paper Sec. 4.2.1, Conclusion 4).

With contact separation, Eq. (1) is ``x'' + 2 n x' + omega_n^2 x = max(k_n x(t - tau), -mu N0 / m)``
(:mod:`squeal_delay.simulation.simulate`). It is piecewise linear and positively homogeneous: with
``c = mu N0 / (m |k_n|)`` and ``x = sign(k_n) c y``,

    y'' + 2 n y' + omega_n^2 y = k_n max(y(t - tau), -1),

so the orbit's shape and period do not depend on N0, m or mu, which only scale it by c. This module solves
for the orbit normalised once more by its amplitude A = max y: ``w = y / A`` obeys

    w'' + 2 n w' + omega_n^2 w = k_n max(w(t - tau), -eps),   eps = 1 / A,               (P)

with ``w(0) = 1`` and ``w'(0) = 0`` (the maximum at t = 0; these two conditions fix the phase and the
amplitude), and the period T and eps as unknowns. eps runs over (0, 1]: eps = 1 is the orbit's birth at a
crossing of the stability chart (the linear centre cos(omega t), which just touches the floor), eps -> 0 is an
orbit of unbounded amplitude, and eps = 0 itself, ``max(w(t - tau), 0)``, is solved directly: it gives the
exact edge of the bounded band (the delay, or coupling, at which the amplitude becomes infinite) without
continuing to infinity.

Method: orthogonal collocation of periodic solutions of delay equations (Engelborghs, Luzyanina, in 't Hout
and Roose, SIAM J. Sci. Comput. 22 (2000) 1593-1609; the method of DDE-BIFTOOL), with the mesh adapted to
the switching times as in piecewise-smooth continuation (PWSDDE-cont: Barton, Krauskopf and Wilson, Phys. D
219 (2006) 101; Szalai and Jeffrey). In scaled time u = t / T on [0, 1) the state (w, w_u) is a continuous
piecewise polynomial of degree m on a periodic mesh, collocated at the m Gauss-Legendre points of every mesh
interval. The right-hand side loses smoothness where w(t - tau) = -eps: at s_i + tau, where s_i are the times
at which w crosses -eps (the contact opens and closes), and the loss propagates, ever weaker, to s_i + 2 tau,
s_i + 3 tau, ... (mod T). Those times are mesh points: the solution is smooth on every mesh interval and the
collocation keeps its order. The switching times move with the solution, so the solve alternates Newton's
method on a fixed mesh with moving the mesh to the new switching times, until they agree to 1e-10 of T.

Stability: the Floquet multipliers are the eigenvalues of the monodromy operator of the variational equation
``z'' + 2 n z' + omega_n^2 z = k_n H(t) z(t - tau)``, H = 1 where the contact is closed (w(t - tau) > -eps)
and 0 where it is open. The right-hand side is Lipschitz, so no saltation term enters. The operator, from the
history segment on [-tau, 0] to the one a period later, is discretized by the same collocation on the orbit's
mesh (as DDE-BIFTOOL does). The multiplier 1 of the time shift (eigenfunction w') comes out of the
discretization near 1, and its distance from 1 is reported as an accuracy check.

Continuation: pseudo-arclength (Keller) in (state, T, eps, parameter), the parameter tau or k_n, from the birth
at a crossing (eps = 1) to eps = 0, where the branch ends with infinite amplitude; a real multiplier through
+1 is a fold, through -1 a period doubling, a complex pair through the unit circle a torus bifurcation.

The describing function (:func:`squeal_delay.simulation.maps.describing_function`) gives the starting guess of a single
orbit; it is exact only at the birth.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from squeal_delay._lazy import lazy_module
from squeal_delay.errors import InputError, OrbitSolveError
from squeal_delay.progress import Step

# scipy and threadpoolctl load on first use, so that importing this module (for its checks) stays light
scipy = lazy_module("scipy", submodules=("linalg", "sparse.linalg"))

#: Polynomial degree m on every mesh interval, and the number of intervals per period.
DEGREE = 6
INTERVALS = 12
#: How many generations of the switching times' images (s_i + l tau, l = 1..LEVELS) are mesh points.
LEVELS = 3
#: Newton stops when the update is below this (in the scaled unknowns, all of order 1).
NEWTON_TOL = 1e-12
#: ... or when the residual (scaled equations, terms of order 1 to 40) is below this before a step.
RESIDUAL_TOL = 1e-11
#: The mesh has settled when no breakpoint moves by more than this (of the period) between two Newton solves.
#: Near a birth the switching times move by 1e-12 for a rounding-level change of eps (w crosses -eps almost
#: tangentially there), so a tighter bound is never met; a breakpoint off the kink by 1e-10 T changes the
#: solution by far less than the discretization error.
MESH_TOL = 1e-10
#: While the mesh still moves by more than LOOSE_MESH, Newton stops at LOOSE_TOL: the solution on a mesh about to
#: move is only a start for the next (the last rounds, on the settled mesh, solve to NEWTON_TOL).
LOOSE_TOL = 1e-7
LOOSE_MESH = 1e-6


@functools.cache
def _blas_controller():
    """The BLAS libraries loaded, scipy's own OpenBLAS among them: a controller only limits the libraries
    loaded when it was made, and scipy loads lazily here, so it is loaded first (else its solves ran on every
    core, spinning a second thread against the other jobs of a build: 56 s of CPU for 28 s of work)."""
    from threadpoolctl import ThreadpoolController

    scipy.linalg.solve  # noqa: B018 - the attribute access loads scipy.linalg and its BLAS
    return ThreadpoolController()


def _one_blas_thread(func):
    """Run ``func`` with BLAS on one thread: its matrices (about 200 square) solve 2-3 times faster so than
    with OpenBLAS's threads on 2 cores. The limit is lifted when ``func`` returns."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with _blas_controller().limit(limits=1, user_api="blas"):
            return func(*args, **kwargs)

    return wrapper


@functools.cache
def _gauss_points(m: int) -> np.ndarray:
    x, _ = np.polynomial.legendre.leggauss(m)
    return 0.5 * (x + 1.0)


@functools.cache
def _lobatto_nodes(m: int) -> np.ndarray:
    """Chebyshev extreme points on [0, 1]: the interpolation nodes of a mesh interval (both ends included)."""
    return 0.5 * (1.0 - np.cos(np.pi * np.arange(m + 1) / m))


@functools.cache
def _lobatto_weights(m: int) -> np.ndarray:
    return _bary_weights(_lobatto_nodes(m))


@functools.cache
def _sample_basis(m: int, samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Local coordinates of ``samples`` evenly spaced points of an interval (its end excluded), and the Lagrange
    basis values there ((m + 1) x samples): w at those points of every interval is w_local @ basis."""
    theta = np.arange(samples) / samples
    values, _ = _lagrange(_lobatto_nodes(m), _lobatto_weights(m), theta)
    return theta, values.T


def _bary_weights(x: np.ndarray) -> np.ndarray:
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    return 1.0 / diff.prod(axis=1)


def _lagrange(x: np.ndarray, wts: np.ndarray, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values and derivatives of the Lagrange basis on nodes x at points theta (barycentric formulas)."""
    theta = np.asarray(theta, dtype=float)
    diff = theta[:, None] - x[None, :]
    hit = np.abs(diff) < 1e-14
    on_node = hit.any(axis=1)
    diff = np.where(hit, 1.0, diff)
    terms = wts[None, :] / diff
    values = terms / terms.sum(axis=1, keepdims=True)
    s = (1.0 / diff).sum(axis=1, keepdims=True)
    derivs = values * (s - 1.0 / diff)
    if on_node.any():  # the differentiation matrix's row of that node
        dmat = (wts[None, :] / wts[:, None]) / np.where(np.eye(len(x), dtype=bool), 1.0, x[:, None] - x[None, :])
        np.fill_diagonal(dmat, 0.0)
        np.fill_diagonal(dmat, -dmat.sum(axis=1))
        rows = np.nonzero(on_node)[0]
        k = hit[rows].argmax(axis=1)
        values[rows] = 0.0
        values[rows, k] = 1.0
        derivs[rows] = dmat[k]
    return values, derivs


@dataclass(frozen=True)
class _Mesh:
    """A periodic mesh on [0, 1): breakpoints b (b[0] = 0, b[-1] = 1) and the degree m on every interval."""

    breaks: np.ndarray
    degree: int = DEGREE

    @property
    def intervals(self) -> int:
        return len(self.breaks) - 1

    @property
    def size(self) -> int:
        """Number of distinct nodes N (the node at u = 1 is the one at u = 0)."""
        return self.intervals * self.degree

    @property
    def nodes(self) -> np.ndarray:
        x = _lobatto_nodes(self.degree)[:-1]
        h = np.diff(self.breaks)
        return (self.breaks[:-1, None] + h[:, None] * x[None, :]).ravel()

    def collocation_points(self) -> tuple[np.ndarray, np.ndarray]:
        """The m Gauss points of every interval, and the interval each lies in."""
        g = _gauss_points(self.degree)
        h = np.diff(self.breaks)
        pts = (self.breaks[:-1, None] + h[:, None] * g[None, :]).ravel()
        return pts, np.repeat(np.arange(self.intervals), self.degree)

    @functools.cached_property
    def collocation(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(points, their intervals, value matrix E, derivative matrix D) at the collocation points."""
        c, j = self.collocation_points()
        E, D = self.evaluation(c, j)
        return c, j, E, D

    def evaluation(self, points, intervals=None, periodic: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Matrices (len(points) x N) giving the piecewise polynomial's values and u-derivatives at ``points``.

        Points are taken mod 1 when ``periodic``. ``intervals`` forces the interval of each point (for points on
        a breakpoint, which belong to both neighbours)."""
        pts = np.asarray(points, dtype=float)
        if periodic:
            pts = np.mod(pts, 1.0)
        if intervals is None:
            j = np.clip(np.searchsorted(self.breaks, pts, side="right") - 1, 0, self.intervals - 1)
        else:
            j = np.asarray(intervals)
        h = np.diff(self.breaks)[j]
        theta = (pts - self.breaks[j]) / h
        x = _lobatto_nodes(self.degree)
        values, derivs = _lagrange(x, _lobatto_weights(self.degree), theta)
        cols = (j[:, None] * self.degree + np.arange(self.degree + 1)[None, :]) % self.size
        value = np.zeros((len(pts), self.size))
        deriv = np.zeros((len(pts), self.size))
        rows = np.arange(len(pts))[:, None]
        if self.intervals > 1:  # the m + 1 columns of a row are distinct
            value[rows, cols] = values
            deriv[rows, cols] = derivs / h[:, None]
        else:
            np.add.at(value, (np.broadcast_to(rows, cols.shape), cols), values)
            np.add.at(deriv, (np.broadcast_to(rows, cols.shape), cols), derivs / h[:, None])
        return value, deriv


#: The scalar unknowns in the order the solver keeps them: period, 1 / amplitude, delay, coupling (scaled).
_SCALARS = ("period", "eps", "delay", "coupling")


@dataclass(frozen=True)
class _State:
    """A point of problem (P) in scaled form: time in units of 1 / omega_n, so that

    w_uu + 2 zeta T w_u + T^2 w = T^2 k max(w(u - tau / T), -eps),  u in [0, 1),

    with T = omega_n * period, tau = omega_n * delay and k = k_n / omega_n^2 (all of order 1)."""

    mesh: _Mesh
    w: np.ndarray
    v: np.ndarray
    period: float
    eps: float
    delay: float
    coupling: float

    def scalars(self) -> np.ndarray:
        return np.array([getattr(self, k) for k in _SCALARS])


def _residual(s: _State, zeta: float, jacobian: bool = True):
    """Residual of the collocation equations, phase and amplitude conditions, and the Jacobian: columns for
    w (N), v (N) and the scalars in :data:`_SCALARS` order (4)."""
    mesh, w, v, T, eps, tau, k = s.mesh, s.w, s.v, s.period, s.eps, s.delay, s.coupling
    n = mesh.size
    c, j, E, D = mesh.collocation
    P, Pd = mesh.evaluation(c - tau / T)
    wd = P @ w
    closed = wd > -eps
    g = np.where(closed, wd, -eps)
    Ew, Ev = E @ w, E @ v
    r = np.concatenate([D @ w - Ev, D @ v + 2 * zeta * T * Ev + T * T * Ew - T * T * k * g, [v[0]], [w[0] - 1.0]])
    if not jacobian:
        return r, None
    h = closed.astype(float)
    wdu = Pd @ w
    J = np.zeros((2 * n + 2, 2 * n + 4))
    J[:n, :n] = D
    J[:n, n : 2 * n] = -E
    J[n : 2 * n, :n] = T * T * E - (T * T * k) * (h[:, None] * P)
    J[n : 2 * n, n : 2 * n] = D + 2 * zeta * T * E
    J[n : 2 * n, 2 * n] = 2 * zeta * Ev + 2 * T * Ew - 2 * T * k * g - k * tau * h * wdu
    J[n : 2 * n, 2 * n + 1] = T * T * k * (1.0 - h)
    J[n : 2 * n, 2 * n + 2] = T * k * h * wdu
    J[n : 2 * n, 2 * n + 3] = -T * T * g
    J[2 * n, n] = 1.0
    J[2 * n + 1, 0] = 1.0
    return r, J


def _newton(
    s: _State, zeta: float, free: tuple[str, ...], extra=None, max_iter: int = 30, tol: float = NEWTON_TOL
) -> _State:
    """Newton's method on the collocation system with the scalars ``free`` as unknowns beside w and v.

    ``extra = (row, target)`` adds one linear equation ``row . p = target`` over the free scalars p (the
    arclength condition of a continuation step); then ``free`` holds one scalar more than the system is square
    in. It does not involve w and v, so it survives a change of mesh."""
    n = s.mesh.size
    cols = np.concatenate([np.arange(2 * n), [2 * n + _SCALARS.index(f) for f in free]])
    for _ in range(max_iter):
        r, J = _residual(s, zeta)
        if extra is None and np.max(np.abs(r)) < RESIDUAL_TOL * tol / NEWTON_TOL:  # converged: no solve needed
            return s
        A = J[:, cols]
        if extra is not None:  # a linear condition on the free scalars (the continuation's arclength)
            row, target = extra
            A = np.vstack([A, np.concatenate([np.zeros(2 * n), row])])
            r = np.concatenate([r, [row @ np.array([getattr(s, f) for f in free]) - target]])
        if A.shape[0] != A.shape[1]:
            raise ValueError(f"free scalars {free} do not make the system square")
        if not np.all(np.isfinite(A)) or not np.all(np.isfinite(r)):
            raise OrbitSolveError("the Newton iterate left the finite numbers")
        try:
            dx = scipy.linalg.solve(A, -r, check_finite=False)
        except (np.linalg.LinAlgError, ValueError):
            raise OrbitSolveError("singular Jacobian") from None
        s = _with_unknowns(s, free, _unknowns(s, free) + dx)
        if s.period <= 0 or s.eps < -1e-9:
            raise OrbitSolveError("the Newton iterate left the admissible range (period > 0, eps >= 0)")
        if np.max(np.abs(dx)) < tol * max(1.0, np.max(np.abs(s.v))):
            return s
    raise OrbitSolveError(f"Newton's method did not converge in {max_iter} iterations")


def _unknowns(s: _State, free: tuple[str, ...]) -> np.ndarray:
    return np.concatenate([s.w, s.v, [getattr(s, f) for f in free]])


def _with_unknowns(s: _State, free: tuple[str, ...], x: np.ndarray) -> _State:
    n = s.mesh.size
    return replace(s, w=x[:n], v=x[n : 2 * n], **{f: float(x[2 * n + i]) for i, f in enumerate(free)})


def _sampled(mesh: _Mesh, coef: np.ndarray, per_interval: int) -> tuple[np.ndarray, np.ndarray]:
    """(points, values) of the piecewise polynomial at ``per_interval`` evenly spaced points of every interval."""
    theta, basis = _sample_basis(mesh.degree, per_interval)
    cols = (np.arange(mesh.intervals)[:, None] * mesh.degree + np.arange(mesh.degree + 1)[None, :]) % mesh.size
    h = np.diff(mesh.breaks)
    pts = (mesh.breaks[:-1, None] + h[:, None] * theta[None, :]).ravel()
    return pts, (coef[cols] @ basis).ravel()


def _crossings(s: _State, level: float, samples: int = 6) -> np.ndarray:
    """Times u in [0, 1) at which w crosses ``level`` (sign changes of w - level), refined by Newton."""
    mesh = s.mesh
    pts, values = _sampled(mesh, s.w, samples * mesh.degree)
    f = values - level
    f_next = np.roll(f, -1)
    idx = np.nonzero((f > 0) != (f_next > 0))[0]
    out = []
    for i in idx:
        a, b = pts[i], pts[i + 1] if i + 1 < len(pts) else 1.0
        fa, fb = f[i], f_next[i]
        u = a + (b - a) * fa / (fa - fb) if fa != fb else a
        for _ in range(20):  # Newton, kept inside [a, b]
            val, der = _local(mesh, s.w, u % 1.0)
            val -= level
            step = val / der if der != 0 else 0.0
            u_new = min(max(u - step, a), b)
            if abs(u_new - u) < 1e-15:
                break
            u = u_new
        out.append(u % 1.0)
    return np.sort(np.array(out))


def _required_points(s: _State, levels: int = LEVELS) -> np.ndarray:
    """0 (the phase condition's point) and the switching times' images s_i + l tau / T (mod 1), l = 1..levels."""
    switches = _crossings(s, -s.eps)
    shift = s.delay / s.period
    pts = [0.0] + [float((x + l * shift) % 1.0) for x in switches for l in range(1, levels + 1)]
    pts = np.sort(np.mod(pts, 1.0))
    keep = [pts[0]]
    for p in pts[1:]:
        if p - keep[-1] > 1e-10 and 1.0 - p > 1e-10:
            keep.append(p)
    return np.array(keep)


def _mesh_through(points: np.ndarray, intervals: int, degree: int, counts=None) -> tuple[_Mesh, np.ndarray]:
    """A mesh with the given points as breakpoints and the gaps between them split evenly, about ``intervals``
    intervals in all; ``counts`` (intervals per gap) kept from a previous mesh with as many points."""
    ends = np.append(points, 1.0)
    gaps = np.diff(ends)
    if counts is None or len(counts) != len(gaps):
        counts = np.maximum(1, np.round(gaps * intervals)).astype(int)
    breaks = np.concatenate(
        [a + (b - a) * np.arange(c) / c for a, b, c in zip(ends[:-1], ends[1:], counts)] + [np.array([1.0])]
    )
    return _Mesh(breaks, degree), counts


def _remesh(s: _State, mesh: _Mesh) -> _State:
    value, _ = s.mesh.evaluation(mesh.nodes)
    return replace(s, mesh=mesh, w=value @ s.w, v=value @ s.v)


def _solve(
    s: _State, zeta: float, free: tuple[str, ...], extra=None, levels: int = LEVELS, intervals=INTERVALS, max_iter=30
):
    """Newton on a fixed mesh, then the mesh moved to the new switching times, until they stop moving."""
    counts = None
    tol = LOOSE_TOL
    for _ in range(25):
        s = _newton(s, zeta, free, extra, max_iter=max_iter, tol=tol)
        mesh, counts = _mesh_through(_required_points(s, levels), intervals, s.mesh.degree, counts)
        same = len(mesh.breaks) == len(s.mesh.breaks)
        moved = np.max(np.abs(mesh.breaks - s.mesh.breaks)) if same else np.inf
        if moved < MESH_TOL and tol == NEWTON_TOL:
            return s
        if moved < LOOSE_MESH:  # the mesh has nearly settled: the next rounds solve to full accuracy
            tol = NEWTON_TOL
        if moved >= MESH_TOL:
            s = _remesh(s, mesh)
    raise OrbitSolveError("the switching times did not settle")


def _monodromy(s: _State, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator of the variational equation about the orbit ``s`` (module
    docstring), and the vector of the time-shift eigenfunction w_u in its coordinates.

    Coordinates: z at the nodes of the mesh intervals, repeated periodically to the left, that meet
    [-tau / T, 0], then z_u(0). One period of collocation maps them to the same nodes shifted by one period."""
    mesh = s.mesh
    n, m = mesh.size, mesh.degree
    shift = s.delay / s.period
    K = int(math.ceil(shift - 1e-14))  # periods of history the delay reaches back
    T, k = s.period, s.coupling
    # extended nodes: index e = (p + K) n + i at u = p + node_i, p = -K..0, and e = (K + 1) n at u = 1
    first_interval = int(np.searchsorted(mesh.breaks, (-shift) % 1.0, side="right") - 1) if K else 0
    e0 = first_interval * m  # first history node, extended index (period -K)
    hist = np.arange(e0, K * n + 1)  # z at these extended nodes (the last is u = 0)
    nh = len(hist) + 1  # plus z_u(0)
    c, j, E, D = mesh.collocation  # periodic columns: node n is node 0
    # the same on [0, 1] with the last interval's end as node n (not wrapped to node 0)
    Ecol = _nonperiodic(E, j, m, n)
    Dcol = _nonperiodic(D, j, m, n)
    # delayed points c - shift, in extended coordinates
    dpts = c - shift
    period_of = np.floor(dpts).astype(int)  # -K..0
    P, _ = mesh.evaluation(dpts - period_of)
    jd = np.clip(np.searchsorted(mesh.breaks, dpts - period_of, side="right") - 1, 0, mesh.intervals - 1)
    Pcol = _nonperiodic(P, jd, m, n)  # columns 0..n within a period
    closed = (P @ s.w > -s.eps).astype(float)
    total = (K + 1) * n + 1
    Pext = np.zeros((n, total))
    for p in np.unique(period_of):
        rows = period_of == p
        base = (p + K) * n
        Pext[rows, base : base + n + 1] += Pcol[rows]
    # unknowns: z at extended nodes K n + 1 .. (K + 1) n (n values), z_u at nodes 1..n of [0, 1] (n values)
    # equations: Dcol z - Ecol zu = 0;  Dcol zu + 2 zeta T Ecol zu + T^2 Ecol z - T^2 k H Pext z = 0
    Zmat = np.zeros((n, total))
    Zmat[:, K * n : K * n + n + 1] = Dcol
    Zval = np.zeros((n, total))
    Zval[:, K * n : K * n + n + 1] = Ecol
    top_z = Zmat  # rows of eq. 1 acting on z
    bot_z = T * T * Zval - (T * T * k) * closed[:, None] * Pext
    top_zu = -Ecol  # acting on z_u at nodes 0..n of [0, 1]
    bot_zu = Dcol + 2 * zeta * T * Ecol
    new_z = np.arange(K * n + 1, total)
    A = np.block([[top_z[:, new_z], top_zu[:, 1:]], [bot_z[:, new_z], bot_zu[:, 1:]]])
    B = np.zeros((2 * n, nh))
    B[:n, : nh - 1] = top_z[:, hist]
    B[n:, : nh - 1] = bot_z[:, hist]
    B[:n, nh - 1] = top_zu[:, 0]
    B[n:, nh - 1] = bot_zu[:, 0]
    sol = -scipy.linalg.solve(A, B, check_finite=False)  # (2n, nh): new z and z_u from the history
    U = np.zeros((nh, nh))
    for r, e in enumerate(hist):
        later = e + n
        if later <= K * n:
            U[r, np.searchsorted(hist, later)] = 1.0
        else:
            U[r] = sol[later - K * n - 1]
    U[nh - 1] = sol[2 * n - 1]
    # the time-shift eigenfunction: z = w_u at the history nodes, z_u(0) = w_uu(0)
    z = s.v[hist % n]
    _, dv = mesh.evaluation(np.array([0.0]), np.array([0]))
    trivial = np.append(z, dv[0] @ s.v)
    return U, trivial


def _nonperiodic(M: np.ndarray, j: np.ndarray, m: int, n: int) -> np.ndarray:
    """Columns 0..n (n + 1) of a periodic evaluation matrix, a row of interval j taking its last node as n
    when the interval is the last one (where the periodic matrix wrapped it to column 0)."""
    out = np.zeros((M.shape[0], n + 1))
    out[:, :n] = M
    last = j == (n // m - 1)
    out[last, n] = M[last, 0]
    out[last, 0] = 0.0
    return out


#: Above this many history coordinates the multipliers come from ARPACK (the largest few), not a dense solve.
DENSE_EIG_MAX = 160


def _multipliers(s: _State, zeta: float) -> tuple[np.ndarray, int]:
    """Floquet multipliers, largest modulus first, and the index of the trivial one: the multiplier nearest the
    Rayleigh quotient of the time-shift eigenfunction (both are 1 in exact arithmetic)."""
    U, trivial = _monodromy(s, zeta)
    if len(U) <= DENSE_EIG_MAX:
        mu = scipy.linalg.eigvals(U, check_finite=False)
    else:
        try:
            mu = scipy.sparse.linalg.eigs(
                U, k=10, which="LM", tol=1e-14, return_eigenvectors=False, v0=np.ones(len(U)), maxiter=5000
            )
        except scipy.sparse.linalg.ArpackNoConvergence:  # clustered multipliers: the dense solve always works
            mu = scipy.linalg.eigvals(U, check_finite=False)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    rq = (trivial @ (U @ trivial)) / (trivial @ trivial)
    return mu, int(np.argmin(np.abs(mu - rq)))


# --- the describing function's guess, the birth points ------------------------------------------------------------


def _df_ratio_to_eps(ratio: float) -> float:
    """eps = 1 / A at which the describing function N(A) / k_n = 1/2 + (2 a + sin 2 a) / (2 pi), a = asin(eps),
    equals ``ratio`` (in (1/2, 1))."""
    lo, hi = 0.0, 0.5 * math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 0.5 + (2 * mid + math.sin(2 * mid)) / (2 * math.pi) < ratio:
            lo = mid
        else:
            hi = mid
    return math.sin(0.5 * (lo + hi))


def _phase(omega: float, zeta: float, delay: float) -> float:
    """arg((1 - W^2 + 2 i zeta W) exp(i W tau)), unwrapped (increasing in W from 0), scaled units."""
    return math.atan2(2 * zeta * omega, 1 - omega * omega) + omega * delay


def _critical_frequencies(zeta: float, coupling_abs: float, delay: float, sign: float) -> list[float]:
    """Scaled frequencies W > 0 at which (1 - W^2 + 2 i zeta W) exp(i W tau) is real with the sign of the
    coupling and modulus at most ``coupling_abs``: where a linear system with a smaller coupling of that sign
    is critical at this delay. The phase increases with W, so each target 2 pi l (or pi + 2 pi l) has one root,
    found by bisection for all targets at once."""
    w_max = math.sqrt(1.0 + coupling_abs) + 2 * zeta + 1e-9
    top = _phase(w_max, zeta, delay)
    targets = np.arange(math.pi if sign < 0 else 2 * math.pi, top, 2 * math.pi)  # W = 0 is the static root
    if len(targets) == 0:
        return []
    lo = np.full(len(targets), 1e-12)
    hi = np.full(len(targets), w_max)
    for _ in range(26):  # bisection to 2^-26 of the bracket, then Newton (the phase is smooth and increasing)
        mid = 0.5 * (lo + hi)
        below = np.arctan2(2 * zeta * mid, 1 - mid * mid) + mid * delay < targets
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    w = 0.5 * (lo + hi)
    for _ in range(4):
        f = np.arctan2(2 * zeta * w, 1 - w * w) + w * delay - targets
        df = 2 * zeta * (1 + w * w) / ((1 - w * w) ** 2 + 4 * zeta * zeta * w * w) + delay
        w = np.clip(w - f / df, lo, hi)
    return [float(x) for x in w]


def _df_guesses(zeta: float, coupling: float, delay: float) -> list[tuple[float, float]]:
    """(T, eps) of every describing-function orbit at this delay (scaled units): harmonic balance of (P) with
    max(., -eps) replaced by its describing function."""
    out = []
    for w in _critical_frequencies(zeta, abs(coupling), delay, math.copysign(1.0, coupling)):
        ratio = abs(complex(1 - w * w, 2 * zeta * w)) / abs(coupling)
        if 0.5 < ratio < 1.0:
            out.append((2 * math.pi / w, _df_ratio_to_eps(ratio)))
    return out


def _start(period: float, eps: float, delay: float, coupling: float, intervals=INTERVALS, degree=DEGREE) -> _State:
    """The sinusoid w = cos(2 pi u) as a first guess, on a mesh through its switching times' images."""
    mesh, _ = _mesh_through(np.array([0.0]), intervals, degree)
    guess = _State(
        mesh, np.cos(2 * np.pi * mesh.nodes), -2 * np.pi * np.sin(2 * np.pi * mesh.nodes), period, eps, delay, coupling
    )
    mesh, _ = _mesh_through(_required_points(guess), intervals, degree)
    u = mesh.nodes
    return replace(guess, mesh=mesh, w=np.cos(2 * np.pi * u), v=-2 * np.pi * np.sin(2 * np.pi * u))


# --- what an orbit is, in SI units ------------------------------------------------------------------------------

#: ``status`` of :func:`periodic_orbit`.
ORBIT_STATUS = ("orbit", "no_orbit_equilibrium_stable", "unbounded")

#: Columns of :func:`branch_rows` (the ``orbit-branch`` command's CSV).
BRANCH_COLUMNS = (
    "delay_s",
    "period_s",
    "freq_hz",
    "x_max_m",
    "x_min_m",
    "open_fraction",
    "floquet_max_abs",
    "stable",
    "df_x_max_m",
)


@dataclass(frozen=True)
class OrbitPoint:
    """One periodic orbit of the contact-separation model, in SI units.

    Attributes
    ----------
    delay_s, coupling_per_s2:
        The delay tau (s) and coupling k_n (1/s^2) it belongs to.
    period_s, freq_hz:
        Period T (s) and frequency 1 / T (Hz).
    x_max_m, x_min_m:
        Largest and smallest displacement over the period (m); infinite at the band's edge (eps = 0).
    open_fraction:
        Fraction of the period during which the contact is open (friction gone: k_n x(t - tau) < -mu N0 / m).
    multipliers:
        Floquet multipliers, largest modulus first (the trivial one included).
    floquet_max_abs:
        Largest modulus of a multiplier other than the trivial one; the orbit is stable when it is < 1.
    trivial_multiplier_error:
        |mu_trivial - 1|: the discretization's accuracy check (0 in exact arithmetic).
    eps:
        1 / A, the floor over the amplitude in the scaled problem (P): 1 at the birth, 0 at the band's edge.
    """

    delay_s: float
    coupling_per_s2: float
    period_s: float
    freq_hz: float
    x_max_m: float
    x_min_m: float
    open_fraction: float
    multipliers: tuple
    floquet_max_abs: float
    trivial_multiplier_error: float
    eps: float

    @property
    def stable(self) -> bool:
        return bool(self.floquet_max_abs < 1.0)


@dataclass(frozen=True)
class _Scale:
    """Conversion between the scaled problem (P) and SI units for one mode and contact."""

    omega_n: float
    zeta: float
    coupling_per_s2: float
    floor_m_s2: float  # mu N0 / m > 0

    @classmethod
    def of(cls, mode, contact) -> _Scale:
        return cls(mode.natural_frequency_rad_s, mode.damping_ratio, mode.coupling_per_s2, -contact.friction_floor_m_s2)

    def with_coupling(self, coupling_per_s2: float) -> _Scale:
        return replace(self, coupling_per_s2=coupling_per_s2)

    @property
    def k(self) -> float:
        return self.coupling_per_s2 / self.omega_n**2

    def x_per_y(self, coupling_per_s2: float) -> float:
        """x = sign(k_n) c y with c = mu N0 / (m |k_n|) (m per unit of y)."""
        return math.copysign(self.floor_m_s2 / abs(coupling_per_s2), coupling_per_s2)


def _local(mesh: _Mesh, coef: np.ndarray, u: float) -> tuple[float, float]:
    """w and w_u at one point, from its interval's m + 1 nodes only."""
    j = min(max(int(np.searchsorted(mesh.breaks, u, side="right")) - 1, 0), mesh.intervals - 1)
    h = mesh.breaks[j + 1] - mesh.breaks[j]
    x = _lobatto_nodes(mesh.degree)
    values, derivs = _lagrange(x, _lobatto_weights(mesh.degree), np.array([(u - mesh.breaks[j]) / h]))
    c = coef[(j * mesh.degree + np.arange(mesh.degree + 1)) % mesh.size]
    return float(values[0] @ c), float(derivs[0] @ c) / h


def _extremes(s: _State) -> tuple[float, float]:
    """Largest and smallest w over the period: the samples' extremes refined by the secant method on w_u = 0
    inside the sample spacing around them."""
    mesh = s.mesh
    pts, ws = _sampled(mesh, s.w, 8 * mesh.degree)
    step = float(np.max(np.diff(mesh.breaks))) / (8 * mesh.degree)
    out = []
    for i in (int(np.argmax(ws)), int(np.argmin(ws))):
        a, b = pts[i] - step, pts[i] + step
        da, db = _local(mesh, s.w, a % 1.0)[1], _local(mesh, s.w, b % 1.0)[1]
        best = ws[i]
        if da * db < 0:
            for _ in range(40):  # regula falsi (Illinois) on the derivative
                c = b - db * (b - a) / (db - da)
                wc, dc = _local(mesh, s.w, c % 1.0)
                best = wc
                if abs(dc) < 1e-13 or b - a < 1e-15:
                    break
                if dc * db < 0:
                    a, da = b, db
                else:
                    da *= 0.5
                b, db = c, dc
        out.append(best)
    return max(out[0], ws.max()), min(out[1], ws.min())


def _open_fraction(s: _State) -> float:
    switches = _crossings(s, -s.eps)
    if len(switches) == 0:
        return 0.0
    ends = np.append(switches, switches[0] + 1.0)
    mids = 0.5 * (ends[:-1] + ends[1:])
    value, _ = s.mesh.evaluation(mids)
    below = value @ s.w < -s.eps
    return float(np.sum(np.diff(ends)[below]))


def _summary(s: _State, scale: _Scale) -> OrbitPoint:
    mu, i = _multipliers(s, scale.zeta)
    others = np.delete(mu, i)
    kn = s.coupling * scale.omega_n**2
    hi, lo = _extremes(s)
    if s.eps > 0:
        a = scale.x_per_y(kn) / s.eps
        x_max, x_min = (a * hi, a * lo) if a > 0 else (a * lo, a * hi)
    else:
        x_max, x_min = math.inf, -math.inf
    period = s.period / scale.omega_n
    return OrbitPoint(
        delay_s=s.delay / scale.omega_n,
        coupling_per_s2=kn,
        period_s=period,
        freq_hz=1.0 / period,
        x_max_m=float(x_max),
        x_min_m=float(x_min),
        open_fraction=_open_fraction(s),
        multipliers=tuple(complex(z) for z in mu),
        floquet_max_abs=float(np.max(np.abs(others))) if len(others) else 0.0,
        trivial_multiplier_error=float(abs(mu[i] - 1.0)),
        eps=float(s.eps),
    )


def _waveform(s: _State, scale: _Scale, points: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, x_m) over one period of the orbit, t = 0 at the largest displacement of w."""
    u = np.linspace(0.0, 1.0, points, endpoint=False)
    value, _ = s.mesh.evaluation(u)
    kn = s.coupling * scale.omega_n**2
    return u * s.period / scale.omega_n, (scale.x_per_y(kn) / s.eps) * (value @ s.w)


# --- continuation -------------------------------------------------------------------------------------------------

#: Continuation parameters: name -> the scalar of (P) it is.
PARAMETERS = {"delay": "delay", "coupling": "coupling"}

#: eps of the first point of a branch: just below the birth's eps = 1, where the open interval is 2.8 % of T.
BIRTH_EPS = 0.999


@dataclass(frozen=True)
class Bifurcation:
    """A point of a branch where it ends or its stability changes.

    ``kind``: ``fold`` (a real multiplier through +1: the branch turns back), ``period_doubling`` (through -1),
    ``torus`` (a complex pair through the unit circle), or ``edge`` (the amplitude becomes infinite: eps -> 0,
    the bounded band's end). ``multiplier`` is the critical one (None at an edge)."""

    kind: str
    point: OrbitPoint
    multiplier: complex | None = None


@dataclass(frozen=True)
class Branch:
    """A branch of orbits from its birth at a crossing to where it ends, in continuation order.

    ``end`` says why it ends: ``edge`` (amplitude -> infinity), ``range`` (the parameter left the range asked
    for), ``birth`` (it came back to eps = 1: another crossing), ``steps`` (the step budget ran out) or
    ``failed`` (the corrector failed at the smallest step)."""

    parameter: str
    birth: float  # the crossing's parameter value (s or 1/s^2)
    birth_freq_hz: float
    points: tuple[OrbitPoint, ...]
    bifurcations: tuple[Bifurcation, ...]
    end: str
    states: tuple = field(default=(), repr=False, compare=False)


def _tangent(s: _State, zeta: float, free: tuple[str, ...], previous: np.ndarray | None):
    """The branch's tangent at ``s``: (scalar part, full vector over w, v and the free scalars), scaled so that
    the scalar part (the three free scalars) has unit length, oriented along ``previous`` (a scalar part) or,
    without one, so that eps decreases."""
    n = s.mesh.size
    _, J = _residual(s, zeta)
    cols = np.concatenate([np.arange(2 * n), [2 * n + _SCALARS.index(f) for f in free]])
    guide = np.zeros(len(free))
    if previous is None:
        guide[free.index("eps")] = -1.0
    else:
        guide = previous
    A = np.vstack([J[:, cols], np.concatenate([np.zeros(2 * n), guide])])
    rhs = np.zeros(A.shape[0])
    rhs[-1] = 1.0
    try:
        t = scipy.linalg.solve(A, rhs, check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        raise OrbitSolveError("singular bordered Jacobian at a branch point") from None
    t = t / np.linalg.norm(t[2 * n :])
    return t[2 * n :], t


def _fixed_parameter_solve(s: _State, zeta: float, param: str, value: float) -> _State:
    """The orbit of the branch through ``s`` at parameter ``value`` (period and eps free)."""
    return _solve(replace(s, **{param: value}), zeta, ("period", "eps"))


def _critical_kind(mu: complex) -> str:
    if abs(mu.imag) < 1e-6 * max(1.0, abs(mu)):
        return "fold" if mu.real > 0 else "period_doubling"
    return "torus"


def _continue(
    s: _State,
    scale: _Scale,
    param: str,
    lo: float,
    hi: float,
    max_step: float = 0.05,
    max_steps: int = 2000,
    first_step: float = 0.01,
    min_step: float = 1e-7,
    summaries: bool = True,
) -> tuple[list[_State], list[OrbitPoint], list[Bifurcation], str]:
    """Pseudo-arclength continuation of the branch through ``s`` (eps decreasing first) with ``param`` free,
    while the parameter stays in [lo, hi] (scaled units). Returns states, their summaries, bifurcations, end.

    Without ``summaries`` no multipliers are computed (and no stability change located): a quick trace of
    where the branch goes."""
    zeta = scale.zeta
    free = ("period", "eps", param)
    k = free.index(param)
    summary = (lambda st: _summary(st, scale)) if summaries else (lambda st: None)
    states, points, bifs = [s], [summary(s)], []
    ts, tf = _tangent(s, zeta, free, None)
    h, end = first_step, "steps"
    while len(states) < max_steps:
        base = states[-1]
        x0 = np.array([getattr(base, f) for f in free])
        pred = _with_unknowns(base, free, _unknowns(base, free) + h * tf)
        if pred.eps <= 0.0:  # the branch reaches eps = 0 within this step: its edge, solved for directly
            try:
                edge = _solve(replace(base, eps=0.0), zeta, ("period", param))
            except OrbitSolveError:
                h *= 0.5
                if h < min_step:
                    end = "failed"
                    break
                continue
            value = getattr(edge, param)
            if not lo <= value <= hi:
                states.append(edge)
                points.append(summary(edge))
                states, points, end = _clip(states, points, zeta, scale, param, lo, hi, summary)
                break
            states.append(edge)
            points.append(summary(edge))
            bifs.append(Bifurcation("edge", points[-1]))
            end = "edge"
            break
        try:
            new = _solve(pred, zeta, free, extra=(ts, ts @ x0 + h))
            x1 = np.array([getattr(new, f) for f in free])
            if np.linalg.norm(x1 - x0 - h * ts) > 0.3 * h + 1e-9:  # jumped away from the predicted point
                raise OrbitSolveError("corrector moved too far")
            ts_new, tf_new = _tangent(new, zeta, free, ts)
        except OrbitSolveError:
            h *= 0.5
            if h < min_step:
                end = "failed"
                break
            continue
        point = summary(new)
        value = getattr(new, param)
        crossed = summaries and (
            (points[-1].floquet_max_abs - 1.0) * (point.floquet_max_abs - 1.0) < 0
            and max(abs(points[-1].floquet_max_abs - 1.0), abs(point.floquet_max_abs - 1.0)) > 1e-9
        )
        if crossed and h > 1e-4:  # locate the stability change
            found = _locate(base, ts, tf, x0, h, scale, free)
            if found is not None:
                bifs.append(found)
        if ts_new[k] * ts[k] < 0:  # the parameter turned back: a fold of the branch
            if summaries and not any(b.kind == "fold" for b in bifs[-1:]):
                bifs.append(Bifurcation("fold", point, complex(1.0)))
        if not lo <= value <= hi:
            states.append(new)
            points.append(point)
            states, points, end = _clip(states, points, zeta, scale, param, lo, hi, summary)
            break
        states.append(new)
        points.append(point)
        if new.eps > 1.0 - 0.5 * (1.0 - BIRTH_EPS) and len(states) > 2:
            end = "birth"
            break
        ts, tf = ts_new, tf_new
        h = min(1.5 * h, max_step)
    order = sorted(range(len(bifs)), key=lambda i: i)
    return states, points, [bifs[i] for i in order], end


def _clip(states, points, zeta, scale, param, lo, hi, summary):
    """Replace the last state, which lies outside [lo, hi], by the orbit at the bound it passed."""
    last = getattr(states[-1], param)
    bound = hi if last > hi else lo
    try:
        at = _fixed_parameter_solve(states[-2], zeta, param, bound)
        states = states[:-1] + [at]
        points = points[:-1] + [summary(at)]
    except OrbitSolveError:
        states, points = states[:-1], points[:-1]
    return states, points, "range"


def _locate(base, ts, tf, x0, h, scale, free) -> Bifurcation | None:
    """The point within a step where the largest non-trivial multiplier crosses the unit circle (Illinois)."""
    zeta = scale.zeta

    def at(step):
        pred = _with_unknowns(base, free, _unknowns(base, free) + step * tf)
        st = _solve(pred, zeta, free, extra=(ts, ts @ x0 + step))
        return st, _summary(st, scale)

    a, fa = 0.0, _summary(base, scale).floquet_max_abs - 1.0
    b = h
    try:
        sb, pb = at(b)
    except OrbitSolveError:
        return None
    fb = pb.floquet_max_abs - 1.0
    side = 0
    best = pb
    for _ in range(40):
        if fa == fb:
            break
        c = b - fb * (b - a) / (fb - fa)
        try:
            sc, pc = at(c)
        except OrbitSolveError:
            return None
        fc = pc.floquet_max_abs - 1.0
        best = pc
        if abs(fc) < 1e-10 or abs(b - a) < 1e-12:
            break
        if fc * fb > 0:
            b, fb = c, fc
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
    mu = np.array(best.multipliers)
    others = [z for z in mu if abs(abs(z) - best.floquet_max_abs) < 1e-12]
    crit = others[0] if others else mu[0]
    return Bifurcation(_critical_kind(complex(crit)), best, complex(crit))


# --- births, branches, single orbits, band edges ---------------------------------------------------------------


def _births_in_delay(mode, start_s: float, stop_s: float) -> list[tuple[float, float]]:
    """(delay_s, omega_rad_s) of the crossings where the branches that can reach [start_s, stop_s] are born:
    every crossing inside, and of each crossing frequency the nearest one below the range that destabilizes and
    the nearest one above that restabilizes (a branch lies on the unstable side of its birth, and ends before
    the next crossing of its frequency)."""
    from squeal_delay.stability.direct import analyse

    _, freqs = crossing_frequencies_of(mode)
    if not freqs:
        return []
    reach = stop_s + 1.01 * 2 * math.pi / min(f.omega_rad_s for f in freqs)
    crossings = analyse(mode, reach).crossings
    out = []
    for f in freqs:
        family = [c for c in crossings if abs(c.omega_rad_s - f.omega_rad_s) <= 1e-9 * f.omega_rad_s]
        # a branch lies on the side of its birth where the crossing pair is unstable
        below = [c for c in family if c.delay_s < start_s and c.unstable_after > c.unstable_before]
        above = [c for c in family if c.delay_s > stop_s and c.unstable_after < c.unstable_before]
        inside = [c for c in family if start_s <= c.delay_s <= stop_s]
        out += inside + below[-1:] + above[:1]
    return sorted({(c.delay_s, c.omega_rad_s) for c in out})


def crossing_frequencies_of(mode):
    from squeal_delay.stability.direct import crossing_frequencies

    return crossing_frequencies(mode)


def _births_in_coupling(scale: _Scale, delay_s: float, k_max_abs: float) -> list[tuple[float, float]]:
    """(coupling_per_s2, omega_rad_s) with |k_n| <= k_max_abs at which the linear model is critical at this delay."""
    out = []
    tau = scale.omega_n * delay_s
    for sign in (1.0, -1.0):
        for w in _critical_frequencies(scale.zeta, k_max_abs / scale.omega_n**2, tau, sign):
            k = sign * abs(complex(1 - w * w, 2 * scale.zeta * w))
            if abs(k) * scale.omega_n**2 <= k_max_abs:
                out.append((k * scale.omega_n**2, w * scale.omega_n))
    return sorted(out)


def _birth_state(scale: _Scale, param: str, value_si: float, omega_rad_s: float, other_si: float) -> _State:
    """The first orbit of a branch born at a crossing: eps = BIRTH_EPS, the parameter free."""
    w = omega_rad_s / scale.omega_n
    if param == "delay":
        delay, k = scale.omega_n * value_si, scale.k
    else:
        delay, k = scale.omega_n * other_si, value_si / scale.omega_n**2
    s = _start(2 * math.pi / w, BIRTH_EPS, delay, k)
    return _solve(s, scale.zeta, ("period", param))


@_one_blas_thread
def orbit_branches(
    mode, contact, start_s: float, stop_s: float, max_step: float = 0.05, summaries: bool = True, progress=None
) -> list[Branch]:
    """Every branch of orbits in delay that passes through [start_s, stop_s] (s): born at the crossings of the
    stability chart (Sec. 2.2; :func:`_births_in_delay`) and continued in tau, each point with its Floquet
    multipliers (unless ``summaries`` is false). ``max_step`` bounds the continuation step (scaled
    arclength), hence the spacing of the points. ``progress(text)`` is told of every branch."""
    if not (math.isfinite(start_s) and math.isfinite(stop_s) and 0 < start_s < stop_s):
        raise InputError(f"need 0 < start < stop, got {start_s!r}, {stop_s!r}", parameter="stop_s")
    check_delay_periods(stop_s, mode.natural_frequency_hz, parameter="stop_s")
    check_orbit_coupling(mode)
    scale = _Scale.of(mode, contact)
    longest = MAX_DELAY_PERIODS / mode.natural_frequency_hz
    births = [(t, w) for t, w in _births_in_delay(mode, start_s, stop_s) if t <= longest]
    hi = min(max([stop_s] + [t for t, _ in births]) * 1.5, longest)
    out = []
    for i, (t, w) in enumerate(births, start=1):
        out.append(_branch(scale, "delay", t, w, 0.0, hi, max_step, 0.0, summaries))
        if progress is not None:
            b = out[-1]
            progress(
                Step(
                    f"branch {i}/{len(births)} born at tau = {t:.9g} s: {len(b.points)} orbits, ends: {b.end}",
                    i,
                    len(births),
                )
            )
    return [
        b
        for b in out
        if start_s <= b.birth <= stop_s
        or any(start_s <= st.delay / scale.omega_n <= stop_s for st in b.states)
        or _spans(b, scale, start_s)
    ]


def _spans(branch: Branch, scale: _Scale, delay_s: float) -> bool:
    taus = [st.delay / scale.omega_n for st in branch.states]
    return bool(taus) and min(taus) <= delay_s <= max(taus)


@_one_blas_thread
def coupling_branches(
    mode, contact, delay_s: float, start: float, stop: float, max_step: float = 0.05, progress=None
) -> list[Branch]:
    """Every branch of orbits over the coupling k_n in [start, stop] (1/s^2) at a fixed delay (s): born where
    the linear model is critical at that delay, continued in k_n. ``mode``'s own coupling is not used. The range
    is clipped to the solver's domain |k_n| < omega_n^2 (:func:`check_orbit_coupling`)."""
    if not (math.isfinite(start) and math.isfinite(stop) and start < stop):
        raise InputError(f"need start < stop, got {start!r}, {stop!r}", parameter="stop")
    if not (math.isfinite(delay_s) and delay_s > 0):
        raise InputError(f"delay_s must be a finite number > 0, got {delay_s!r}", parameter="delay_s")
    check_delay_periods(delay_s, mode.natural_frequency_hz)
    scale = _Scale.of(mode, contact)
    wn2 = scale.omega_n**2
    if max(abs(start), abs(stop)) >= wn2:  # the solver's domain: |k_n| < omega_n^2 (check_orbit_coupling)
        start, stop = max(start, -wn2 * (1 - 1e-9)), min(stop, wn2 * (1 - 1e-9))
        if not start < stop:
            raise InputError(
                f"the range of k_n lies outside |k_n| < omega_n^2 = {wn2:.6g} 1/s^2, the solver's domain",
                parameter="start",
            )
    reach = min(max(abs(start), abs(stop)) * 2.0, wn2 * (1 - 1e-9))
    out = []
    # a branch runs from its birth towards larger |k_n|: births beyond the range, or of the other sign, never reach it
    births = [
        (k_c, w)
        for k_c, w in _births_in_coupling(scale, delay_s, max(abs(start), abs(stop)))
        if (k_c > 0 and stop > 0) or (k_c < 0 and start < 0)
    ]
    for i, (k_c, omega) in enumerate(births, start=1):
        out.append(_branch(scale, "coupling", k_c, omega, -reach, reach, max_step, other_si=delay_s))
        if progress is not None:
            b = out[-1]
            progress(
                Step(
                    f"branch {i}/{len(births)} born at k_n = {k_c:.9g} 1/s^2: {len(b.points)} orbits, ends: {b.end}",
                    i,
                    len(births),
                )
            )
    return [b for b in out if any(start <= p.coupling_per_s2 <= stop for p in b.points) or start <= b.birth <= stop]


def _branch(scale, param, birth_si, omega, lo_si, hi_si, max_step, other_si, summaries=True) -> Branch:
    to_scaled = scale.omega_n if param == "delay" else 1.0 / scale.omega_n**2
    sc = scale if param == "delay" else scale.with_coupling(birth_si)
    try:
        s = _birth_state(sc, param, birth_si, omega, other_si)
    except OrbitSolveError:
        return Branch(param, birth_si, omega / (2 * math.pi), (), (), "failed")  # pragma: no cover
    states, points, bifs, end = _continue(
        s, sc, param, lo_si * to_scaled, hi_si * to_scaled, max_step=max_step, summaries=summaries
    )
    return Branch(param, birth_si, omega / (2 * math.pi), tuple(points), tuple(bifs), end, tuple(states))


@dataclass(frozen=True)
class Orbit:
    """The answer for one (mode, delay, contact): is there a squeal limit cycle, how loud, at what pitch.

    ``status``: ``orbit`` (a periodic orbit exists; ``point.stable`` says whether the squeal settles on it),
    ``no_orbit_equilibrium_stable`` (no unstable root: the vibration decays, Sec. 3), or ``unbounded`` (the
    equilibrium is unstable and no branch of orbits reaches this delay: separation cannot bound the growth).
    ``t_s, x_m`` is one period of the orbit (empty without one); ``df_x_max_m`` the describing function's
    amplitude (None where it predicts no orbit)."""

    status: str
    delay_s: float
    unstable_roots: int
    point: OrbitPoint | None = None
    t_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    x_m: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    df_x_max_m: float | None = None
    method: str = ""

    def as_dict(self) -> dict:
        p = self.point
        out = {
            "status": self.status,
            "delay_s": self.delay_s,
            "unstable_roots": self.unstable_roots,
            "period_s": p.period_s if p else None,
            "freq_hz": p.freq_hz if p else None,
            "x_max_m": p.x_max_m if p else None,
            "x_min_m": p.x_min_m if p else None,
            "open_fraction": p.open_fraction if p else None,
            "floquet_max_abs": p.floquet_max_abs if p else None,
            "trivial_multiplier_error": p.trivial_multiplier_error if p else None,
            "stable": p.stable if p else None,
            "df_x_max_m": self.df_x_max_m,
        }
        if p:
            out["multipliers"] = [[z.real, z.imag] for z in p.multipliers[:6]]
        return out


def _df_x_max(scale: _Scale, delay_s: float, freq_hz: float | None = None) -> float | None:
    """The describing function's x_max (m) at this delay: of the guess nearest ``freq_hz`` (or the first)."""
    guesses = _df_guesses(scale.zeta, scale.k, scale.omega_n * delay_s)
    if not guesses:
        return None
    if freq_hz is not None:
        guesses.sort(key=lambda g: abs(scale.omega_n / g[0] - freq_hz))
    return abs(scale.x_per_y(scale.coupling_per_s2)) / guesses[0][1]


#: The longest delay taken, in periods of the mode's natural frequency: the monodromy operator's history grows
#: with tau / T (about 100 coordinates a period), and the crossings with it.
MAX_DELAY_PERIODS = 12.0


def check_orbit_coupling(mode) -> None:
    """Refuse |k_n| >= omega_n^2. For k_n >= omega_n^2 a real root s > 0 exists at every delay (the model diverges
    statically, not in squeal); for k_n <= -omega_n^2 the describing function's orbits have frequencies near
    sqrt(|k_n|) rad/s, far above the mode's, whose delay spans more periods than the solver takes."""
    wn2 = mode.natural_frequency_rad_s**2
    if abs(mode.coupling_per_s2) >= wn2:
        raise InputError(
            f"|k_n| = {abs(mode.coupling_per_s2):g} 1/s^2 is not below omega_n^2 = {wn2:.6g} 1/s^2: "
            + (
                "a real root s > 0 at every delay (static divergence, not a squeal cycle)"
                if mode.coupling_per_s2 > 0
                else "its orbits would oscillate far above the mode's frequency"
            )
            + "; the orbit solver takes |k_n| < omega_n^2",
            parameter="coupling_per_s2",
        )


def check_delay_periods(delay_s: float, natural_frequency_hz: float, parameter: str = "delay_s") -> None:
    """Refuse a delay of more than :data:`MAX_DELAY_PERIODS` natural periods, saying the largest allowed;
    ``parameter`` names the delay given (the error blames it)."""
    periods = delay_s * natural_frequency_hz
    if periods > MAX_DELAY_PERIODS:
        raise InputError(
            f"a delay of {delay_s:g} s spans {periods:.3g} periods of the {natural_frequency_hz:g} Hz mode; the orbit "
            f"solver takes at most {MAX_DELAY_PERIODS:g} (delay <= {MAX_DELAY_PERIODS / natural_frequency_hz:.4g} s)",
            parameter=parameter,
        )


@_one_blas_thread
def periodic_orbit(mode, delay_s: float, contact, points: int = 256, progress=None) -> Orbit:
    """The squeal limit cycle of the contact-separation model at one delay (s) (module docstring).

    The equilibrium's unstable roots come from the direct method (:mod:`squeal_delay.stability.direct`); with none,
    there is no squeal. Otherwise every describing-function orbit at this delay is a starting guess for the
    collocation; if none gives a stable orbit, the branches born at the stability chart's crossings are
    continued to this delay, which finds the orbits the describing function misses near the band's edges.
    The stable orbit is returned if there is one (the most stable if several), else an unstable one."""
    from squeal_delay.stability.direct import analyse

    delay_s = float(delay_s)
    if not (math.isfinite(delay_s) and delay_s > 0):
        raise InputError(f"delay_s must be a finite number > 0, got {delay_s!r}", parameter="delay_s")
    check_delay_periods(delay_s, mode.natural_frequency_hz)
    check_orbit_coupling(mode)
    count = int(analyse(mode, delay_s).unstable_count(delay_s))
    if count == 0:
        return Orbit("no_orbit_equilibrium_stable", delay_s, 0, method="direct method: no unstable root")
    scale = _Scale.of(mode, contact)
    tau = scale.omega_n * delay_s
    found: list[_State] = []
    for period, eps in _df_guesses(scale.zeta, scale.k, tau):
        try:
            found.append(_solve(_start(period, eps, tau, scale.k), scale.zeta, ("period", "eps")))
        except OrbitSolveError:
            pass
    summaries = [_summary(s, scale) for s in found]
    method = "collocation from the describing function's guess"
    if not any(p.stable for p in summaries):
        if progress is not None:
            progress(
                "no stable orbit from the describing function's guesses: continuing the branches from their births"
            )
        for b in orbit_branches(mode, contact, delay_s, delay_s * (1 + 1e-12), max_step=0.1, summaries=False):
            s = _on_branch(b, scale, delay_s)
            if s is not None:
                found.append(s)
                summaries.append(_summary(s, scale))
        method = "collocation, continued from the births at the crossings"
    if not found:
        return Orbit("unbounded", delay_s, count, df_x_max_m=_df_x_max(scale, delay_s), method=method)
    order = sorted(range(len(found)), key=lambda i: (not summaries[i].stable, summaries[i].floquet_max_abs))
    best, point = found[order[0]], summaries[order[0]]
    t, x = _waveform(best, scale, points)
    return Orbit("orbit", delay_s, count, point, t, x, _df_x_max(scale, delay_s, point.freq_hz), method)


def _on_branch(branch: Branch, scale: _Scale, delay_s: float) -> _State | None:
    """The orbit of ``branch`` at this delay, from the branch points on either side of it."""
    tau = scale.omega_n * delay_s
    states = branch.states
    if states and (branch.birth * scale.omega_n - tau) * (states[0].delay - tau) <= 0:  # before the first point
        try:
            return _fixed_parameter_solve(states[0], scale.zeta, "delay", tau)
        except OrbitSolveError:
            return None
    for a, b in zip(states[:-1], states[1:]):
        if (a.delay - tau) * (b.delay - tau) <= 0 and a.eps > 0:
            try:
                return _fixed_parameter_solve(a, scale.zeta, "delay", tau)
            except OrbitSolveError:
                return None
    return None


# --- the bounded band ---------------------------------------------------------------------------------------------

#: Columns of :func:`band_edge_rows`.
BAND_COLUMNS = (
    "parameter",
    "birth",
    "birth_freq_hz",
    "stable_at_birth",
    "band_start_kind",
    "band_start",
    "end",
    "end_value",
    "end_freq_hz",
    "df_edge",
    "df_edge_error",
    "df_edge_error_rel",
)


def describing_function_edge(branch: Branch, mode, delay_s: float | None = None) -> float | None:
    """Where the describing function puts the end of ``branch``: amplitude -> infinity where N(A) -> k_n / 2,
    i.e. where the model with coupling k_n / 2 crosses, on the branch's side of its birth.

    In delay: the nearest crossing of the k_n / 2 model beyond the birth, in the direction the branch runs. In
    coupling (fixed delay): the critical frequency does not depend on the coupling, so the edge is at twice the
    birth's coupling."""
    from squeal_delay.model.mode import ModeParameters
    from squeal_delay.stability.direct import analyse

    if branch.parameter == "coupling":
        return 2.0 * branch.birth
    if not branch.points:
        return None
    rightward = branch.points[-1].delay_s > branch.birth
    half = ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, mode.coupling_per_s2 / 2)
    reach = 2.0 * max(p.delay_s for p in branch.points) + 1e-3
    crossings = analyse(half, reach).crossings
    if rightward:
        later = [c.delay_s for c in crossings if c.delay_s > branch.birth and c.unstable_after > c.unstable_before]
        return min(later) if later else None
    earlier = [c.delay_s for c in crossings if c.delay_s < branch.birth and c.unstable_after < c.unstable_before]
    return max(earlier) if earlier else None


def stable_band(branch: Branch):
    """The first stretch of a branch where its orbits are stable, the bounded squeal: ``(start_kind, start,
    end_kind, end)`` with the kinds ``birth``, a bifurcation's kind (``torus``, ``fold``, ``period_doubling``),
    ``edge`` or the continuation's end, and the OrbitPoints there; None if no orbit of the branch is stable.

    A branch born unstable (its equilibrium has other unstable roots) may become stable at a bifurcation: its
    band starts there."""
    pts = branch.points
    value = (lambda p: p.delay_s) if branch.parameter == "delay" else (lambda p: p.coupling_per_s2)

    def located(k):  # the bifurcation located between points k - 1 and k
        lo, hi = sorted((value(pts[k - 1]), value(pts[k])))
        pad = 1e-9 * max(abs(lo), abs(hi))
        for f in branch.bifurcations:
            if f.kind != "edge" and lo - pad <= value(f.point) <= hi + pad:
                return f.kind, f.point
        return "stability change", pts[k]

    first = next((k for k, p in enumerate(pts) if p.stable and p.eps > 0), None)
    if first is None:
        return None
    start_kind, start = ("birth", pts[0]) if first == 0 else located(first)
    for k in range(first, len(pts)):
        if pts[k].eps == 0:
            return start_kind, start, "edge", pts[k]
        if not pts[k].stable:
            return (start_kind, start, *located(k))
    return start_kind, start, branch.end, pts[-1]


def band_end(branch: Branch) -> tuple[str, OrbitPoint | None]:
    """Where the bounded, stable squeal of a branch ends (:func:`stable_band`); ``("unstable", first point)`` if
    no orbit of the branch is stable."""
    if not branch.points:
        return "failed", None
    band = stable_band(branch)
    if band is None:
        return "unstable", branch.points[0]
    return band[2], band[3]


def band_edge_rows(branches, mode) -> list[dict]:
    """One row per branch (:data:`BAND_COLUMNS`): the birth, where the stable squeal starts and ends and how
    (:func:`stable_band`), and the describing function's edge with its error (df_edge - end, in the parameter's
    unit, and relative to the band's exact width; for a band that starts at its birth)."""
    rows = []
    for b in branches:
        kind, point = band_end(b)
        band = stable_band(b) if b.points else None
        value = start = None
        if point is not None:
            value = point.delay_s if b.parameter == "delay" else point.coupling_per_s2
        if band is not None:  # a band from the birth starts at the crossing itself
            start = (
                b.birth
                if band[0] == "birth"
                else band[1].delay_s
                if b.parameter == "delay"
                else band[1].coupling_per_s2
            )
        df = describing_function_edge(b, mode)
        born = band is not None and band[0] == "birth"  # the describing function's edge is that of a band from birth
        err = None if (df is None or value is None or not born) else df - value
        width = None if value is None or start is None else value - start
        rows.append(
            {
                "parameter": b.parameter,
                "birth": b.birth,
                "birth_freq_hz": b.birth_freq_hz,
                "stable_at_birth": bool(b.points and b.points[0].stable),
                "band_start_kind": None if band is None else band[0],
                "band_start": start,
                "end": kind,
                "end_value": value,
                "end_freq_hz": None if point is None else point.freq_hz,
                "df_edge": df,
                "df_edge_error": err,
                "df_edge_error_rel": None if err is None or not width else err / abs(width),
            }
        )
    return rows


def branch_rows(branches, scale_mode, contact, points: int | None = None, within=None) -> list[dict]:
    """The rows of :data:`BRANCH_COLUMNS` (plus ``coupling_per_s2`` and ``branch``, 1-based) of every branch,
    with the describing function's x_max at each point. ``points`` resamples every branch at that many evenly
    spaced parameter values over its range, or the part of it ``within`` (lo, hi) in SI units (each orbit solved
    there, multipliers included)."""
    scale = _Scale.of(scale_mode, contact)
    rows = []
    for i, b in enumerate(branches, start=1):
        pts = b.points if points is None else _resampled(b, scale, points, within)
        for p in pts:
            sc = _Scale(scale.omega_n, scale.zeta, p.coupling_per_s2, scale.floor_m_s2)
            rows.append(
                {
                    "delay_s": p.delay_s,
                    "period_s": p.period_s,
                    "freq_hz": p.freq_hz,
                    "x_max_m": p.x_max_m,
                    "x_min_m": p.x_min_m,
                    "open_fraction": p.open_fraction,
                    "floquet_max_abs": p.floquet_max_abs,
                    "stable": p.stable,
                    "df_x_max_m": _df_x_max(sc, p.delay_s, p.freq_hz),
                    "coupling_per_s2": p.coupling_per_s2,
                    "branch": i,
                }
            )
    return rows


@_one_blas_thread
def _resampled(branch: Branch, scale: _Scale, count: int, within=None) -> list[OrbitPoint]:
    """The branch's orbits at ``count`` evenly spaced values of its parameter between its first and last point,
    or the part of that span within (lo, hi) (SI); where it folds, the first solution in continuation order."""
    param = branch.parameter
    states = [s for s in branch.states if s.eps > 0]
    if len(states) < 2:
        return list(branch.points)
    values = np.array([getattr(s, param) for s in states])
    lo, hi = values.min(), values.max()
    if within is not None:
        factor = scale.omega_n if param == "delay" else 1.0 / scale.omega_n**2
        lo, hi = max(lo, within[0] * factor), min(hi, within[1] * factor)
        if lo > hi:
            return []
    targets = np.linspace(lo, hi, count)
    out = []
    sc = scale if param == "delay" else scale.with_coupling(branch.birth)
    for v in targets:
        idx = next((i for i in range(len(values) - 1) if (values[i] - v) * (values[i + 1] - v) <= 0), None)
        if idx is None:
            continue
        a = states[idx] if abs(values[idx] - v) <= abs(values[idx + 1] - v) else states[idx + 1]
        try:
            out.append(_summary(_fixed_parameter_solve(a, scale.zeta, param, float(v)), sc))
        except OrbitSolveError:
            continue
    return out


# --- orbits over a row of delays (the propensity map) -------------------------------------------------------------


@_one_blas_thread
def orbits_along_delays(mode, contact, delays_s, unstable_roots) -> list[OrbitPoint | None]:
    """The orbit at each of a row of increasing delays (s) with the given unstable-root counts, or None where
    the equilibrium is stable or no orbit is found.

    The row is swept left to right: every unstable delay is started from its left neighbour's orbits (which
    follows a branch past where the describing function stops predicting one, near the band's edges) and from
    the describing function's guesses of branches not found yet; then right to left from the right neighbour's.
    The stable orbit is kept where there is one (the most stable of several), else the least unstable."""
    scale = _Scale.of(mode, contact)
    delays = np.asarray(delays_s, dtype=float)
    found: list[list[_State]] = [[] for _ in delays]

    def known(idx, period):
        return any(abs(t.period - period) < 2e-2 * period for t in found[idx])

    def attempt(idx, start, max_iter):
        try:
            new = _solve(start, scale.zeta, ("period", "eps"), max_iter=max_iter)
        except OrbitSolveError:
            return
        if not any(_same_orbit(t, new) for t in found[idx]):
            found[idx].append(new)

    for direction in (1, -1):
        order = range(len(delays)) if direction == 1 else range(len(delays) - 1, -1, -1)
        for idx in order:
            if unstable_roots[idx] == 0:
                continue
            tau = scale.omega_n * delays[idx]
            prev = idx - direction
            if 0 <= prev < len(delays):
                before = idx - 2 * direction
                for s in list(found[prev]):
                    if not known(idx, s.period):
                        older = found[before] if 0 <= before < len(delays) else []
                        attempt(idx, _secant(older, s, tau, scale.zeta), 6)
            if direction == 1:
                for period, eps in _df_guesses(scale.zeta, scale.k, tau):
                    if not known(idx, period):
                        attempt(idx, _start(period, eps, tau, scale.k), 12)
    out: list[OrbitPoint | None] = []
    for states in found:
        if not states:
            out.append(None)
            continue
        points = [_summary(s, scale) for s in states]
        out.append(min(points, key=lambda p: (not p.stable, p.floquet_max_abs)))
    return out


def _secant(older: list[_State], s: _State, delay: float, zeta: float) -> _State:
    """The start at ``delay`` from the orbit ``s`` of the neighbouring delay: extrapolated along the line through
    ``s`` and its own neighbour on the same branch (one of ``older``: same period to 2%, as many mesh intervals),
    mesh breakpoints and node values alike, so the switching times move with the solution; or ``s`` itself,
    whichever leaves the smaller residual (the two meshes need not split the period alike)."""
    plain = replace(s, delay=delay)
    for o in older:
        if abs(o.period - s.period) < 2e-2 * s.period and len(o.mesh.breaks) == len(s.mesh.breaks):
            f = (delay - s.delay) / (s.delay - o.delay)
            breaks = s.mesh.breaks + f * (s.mesh.breaks - o.mesh.breaks)
            if not (np.all(np.diff(breaks) > 0) and abs(f) <= 2.0):
                continue
            line = replace(
                plain,
                mesh=_Mesh(breaks, s.mesh.degree),
                w=s.w + f * (s.w - o.w),
                v=s.v + f * (s.v - o.v),
                period=s.period + f * (s.period - o.period),
                eps=min(max(s.eps + f * (s.eps - o.eps), 0.0), 1.0),
            )
            size = [np.max(np.abs(_residual(x, zeta, jacobian=False)[0])) for x in (line, plain)]
            return line if size[0] < size[1] else plain
    return plain


def _same_orbit(a: _State, b: _State) -> bool:
    """Whether two solved states are one orbit (same period and amplitude to 1e-7)."""
    return abs(a.period - b.period) <= 1e-7 * a.period and abs(a.eps - b.eps) <= 1e-7 * max(a.eps, 1e-3)


# --- for the pipeline: a branch's description, and long simulations inside its band -----------------------------

#: Columns of :func:`band_checks`.
CHECK_COLUMNS = (
    "branch",
    "parameter_value",
    "status",
    "amplitude_m",
    "freq_hz",
    "t_end_s",
    "orbit_amplitude_m",
    "orbit_freq_hz",
    "orbit_floquet_max_abs",
)


#: Columns of the band-edge table (keys of :func:`branch_meta`).
EDGE_TABLE_COLUMNS = (
    "parameter",
    "branch",
    "birth",
    "birth_freq_hz",
    "stable_at_birth",
    "band_start_kind",
    "band_start",
    "band_end",
    "band_end_value",
    "band_end_freq_hz",
    "df_edge",
    "df_edge_error",
    "df_edge_error_rel",
    "largest_trivial_multiplier_error",
)


def branch_meta(branches, mode) -> list[dict]:
    """What the pipeline records of each branch beside its rows: birth, bifurcations, end, the band's end and the
    describing function's edge (JSON-ready)."""
    out = []
    for (i, b), row in zip(enumerate(branches, start=1), band_edge_rows(branches, mode)):
        value = (lambda p: p.delay_s) if b.parameter == "delay" else (lambda p: p.coupling_per_s2)
        out.append(
            {
                "branch": i,
                "parameter": b.parameter,
                "birth": b.birth,
                "birth_freq_hz": b.birth_freq_hz,
                "end": b.end,
                "orbits": len(b.points),
                "stable_at_birth": row["stable_at_birth"],
                "band_start_kind": row["band_start_kind"],
                "band_start": row["band_start"],
                "band_end": row["end"],
                "band_end_value": row["end_value"],
                "band_end_freq_hz": row["end_freq_hz"],
                "df_edge": row["df_edge"],
                "df_edge_error": row["df_edge_error"],
                "df_edge_error_rel": row["df_edge_error_rel"],
                "largest_trivial_multiplier_error": max((p.trivial_multiplier_error for p in b.points), default=None),
                "bifurcations": [
                    {
                        "kind": f.kind,
                        "value": value(f.point),
                        "freq_hz": f.point.freq_hz,
                        "multiplier": None if f.multiplier is None else [f.multiplier.real, f.multiplier.imag],
                    }
                    for f in b.bifurcations
                ],
            }
        )
    return out


def band_checks(mode, contact, meta, count: int, dt_s: float, duration_s: float, excitation, delay_s=None):
    """Long simulations (the map's engine, :func:`squeal_delay.simulation.simulate.simulate_summaries`) at
    ``count`` evenly
    spaced parameter values inside the stable band of every branch of ``meta`` (:func:`branch_meta`) that has
    one, beside the orbit there (:func:`periodic_orbit`). A coupling branch is at the fixed ``delay_s``.

    The run settles when four 5 ms windows agree to 1e-5 (which needs a step well below the pipeline's 1e-5 s:
    the kink of max() makes the engine's settled peaks jitter by about 1e-4 there, 1e-6 at 1e-6 s); the bound is
    1e6 times the opening amplitude (so that the large orbits near the band's edge are not taken for unbounded
    growth)."""
    from squeal_delay.model.mode import ModeArrays, ModeParameters
    from squeal_delay.simulation.simulate import STATUS, simulate_summaries

    rows = []
    floor = contact.friction_coefficient * contact.normal_force_N / contact.modal_mass_kg
    for b in meta:
        if b["band_start"] is None or b["band_end"] in ("unstable", "failed") or count == 0:
            continue
        values = b["band_start"] + (b["band_end_value"] - b["band_start"]) * (np.arange(count) + 0.5) / count
        if b["parameter"] == "delay":
            delays = values
            modes = [mode] * count
        else:
            delays = np.full(count, delay_s)
            modes = [ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(v)) for v in values]
        arrays = ModeArrays.of(*modes)
        res = simulate_summaries(
            arrays,
            np.full(count, -floor),
            delays,
            np.full(count, duration_s),
            dt_s,
            excitation,
            1e6 * floor / np.abs(arrays.coupling_per_s2),
            0.005,
            1e-5,
        )
        for k, v in enumerate(values):
            p = periodic_orbit(modes[k], float(delays[k]), contact).point
            rows.append(
                {
                    "branch": b["branch"],
                    "parameter_value": float(v),
                    "status": STATUS[int(res["status"][k])],
                    "amplitude_m": float(res["amplitude_m"][k]),
                    "freq_hz": float(res["freq_hz"][k]),
                    "t_end_s": float(res["t_end_s"][k]),
                    "orbit_amplitude_m": None if p is None else max(p.x_max_m, -p.x_min_m),
                    "orbit_freq_hz": None if p is None else p.freq_hz,
                    "orbit_floquet_max_abs": None if p is None else p.floquet_max_abs,
                }
            )
    return rows


# --- the edges of the bounded bands over a coupling axis -----------------------------------------------------------

#: Columns of :func:`band_edges_over_coupling`.
AXIS_EDGE_COLUMNS = (
    "coupling_per_s2",
    "birth_delay_s",
    "birth_freq_hz",
    "direction",
    "stable_at_birth",
    "end",
    "edge_delay_s",
    "edge_freq_hz",
    "df_edge_delay_s",
)


@_one_blas_thread
def band_edges_over_coupling(mode, contact, couplings, tau_min_s: float, tau_max_s: float, progress=None) -> list[dict]:
    """For every k_n of ``couplings`` (1/s^2, in order), every branch born at a crossing in [tau_min_s, tau_max_s]
    and where it ends with infinite amplitude (eps = 0, solved directly), beside the describing function's edge.

    The edge of a branch is continued from one k_n to the next (one Newton solve from the previous edge); a
    branch seen for the first time is traced from its birth. The edge is the band's end unless the orbit loses
    stability before it (a fold, period doubling or torus: ``orbit-branch`` lists those). ``direction`` says on
    which side of its birth the branch lies (``up``: larger delays); ``stable_at_birth`` whether the equilibrium
    has no other unstable root there (else the orbit is born unstable); ``end`` is ``edge``, or where a branch that
    does not reach eps = 0 ends (``birth``: at another crossing, the whole lobe between them bounded). Couplings
    with |k_n| >= omega_n^2 are skipped (:func:`check_orbit_coupling`)."""
    from squeal_delay.model.mode import ModeParameters
    from squeal_delay.stability.direct import analyse

    check_delay_periods(tau_max_s, mode.natural_frequency_hz)
    rows = []
    previous: dict = {}
    for n, kn in enumerate(couplings):
        m = ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(kn))
        if abs(kn) >= m.natural_frequency_rad_s**2:  # outside the solver's domain (check_orbit_coupling)
            previous = {}
            continue
        scale = _Scale.of(m, contact)
        crossings = [c for c in analyse(m, tau_max_s).crossings if c.delay_s >= tau_min_s]
        half = {
            c.delay_s: c
            for c in analyse(
                ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(kn) / 2), 2 * tau_max_s + 1e-3
            ).crossings
        }
        current = {}
        families = sorted({round(c.omega_rad_s, 6) for c in crossings}, reverse=True)
        for c in crossings:
            key = (families.index(round(c.omega_rad_s, 6)), c.root_tendency, c.sequence_index)
            edge, end = None, "failed"
            if key in previous:
                try:
                    edge = _solve(replace(previous[key], coupling=scale.k), scale.zeta, ("period", "delay"))
                    end = "edge"
                except OrbitSolveError:
                    edge = None
            if edge is None:
                try:
                    start = _birth_state(scale, "delay", c.delay_s, c.omega_rad_s, 0.0)
                    states, _, _, end = _continue(
                        start,
                        scale,
                        "delay",
                        0.0,
                        2 * tau_max_s * scale.omega_n,
                        max_step=0.4,
                        first_step=0.05,
                        summaries=False,
                    )
                    edge = states[-1] if end == "edge" else None
                except OrbitSolveError:
                    edge, end = None, "failed"
            rightward = c.unstable_after > c.unstable_before
            if rightward:
                df = min(
                    (t for t, h in half.items() if t > c.delay_s and h.unstable_after > h.unstable_before), default=None
                )
            else:
                df = max(
                    (t for t, h in half.items() if t < c.delay_s and h.unstable_after < h.unstable_before), default=None
                )
            if edge is not None:
                current[key] = edge
            rows.append(
                {
                    "coupling_per_s2": float(kn),
                    "birth_delay_s": c.delay_s,
                    "birth_freq_hz": c.freq_hz,
                    "direction": "up" if rightward else "down",
                    # born from an equilibrium with no other unstable root: the orbit is stable at its birth
                    "stable_at_birth": (c.unstable_after if rightward else c.unstable_before) == 2,
                    "end": end,
                    "edge_delay_s": None if edge is None else edge.delay / scale.omega_n,
                    "edge_freq_hz": None if edge is None else scale.omega_n / edge.period,
                    "df_edge_delay_s": df,
                }
            )
        previous = current
        if progress is not None and (n + 1) % 20 == 0:
            progress(Step(f"{n + 1}/{len(couplings)} couplings", n + 1, len(couplings)))
    return rows


def read_axis_edges(path) -> list[dict]:
    """The rows of a :data:`AXIS_EDGE_COLUMNS` CSV as :func:`band_edges_over_coupling` returned them."""
    import csv

    text = {"direction", "end"}
    with open(path, newline="", encoding="utf-8") as handle:
        return [
            {
                k: None if v == "" else v if k in text else (v == "true") if k == "stable_at_birth" else float(v)
                for k, v in row.items()
            }
            for row in csv.DictReader(handle)
        ]
