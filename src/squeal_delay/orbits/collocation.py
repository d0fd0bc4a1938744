"""Orthogonal collocation of a periodic orbit of (P) on a mesh through the switching times (the method of the
subpackage's docstring): the mesh and its polynomial basis, the scaled state, the residual and its Jacobian, Newton's
method, and the solve that alternates Newton on a fixed mesh with moving the mesh to the new switching times.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np

from squeal_delay._lazy import lazy_module
from squeal_delay.errors import OrbitSolveError

# scipy and threadpoolctl load on first use, so that importing this module (for its checks) stays light
scipy = lazy_module("scipy", submodules=("linalg", "linalg.lapack", "sparse.linalg"))
# ... and so does the compiled core (numba)
kernels = lazy_module("squeal_delay.orbits.collocation_kernels")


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


def _lu_solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A x = b by LAPACK's getrf and getrs (LU with partial pivoting, as scipy.linalg.solve), without
    scipy.linalg.solve's condition estimate, which costs 15-40% more at the sizes solved here; LinAlgError if A is
    singular. The last digits can differ from scipy.linalg.solve's (it may factor the transpose of a C-ordered
    matrix): the coupled branch study moved by 5e-12 at most."""
    lu, piv, info = scipy.linalg.lapack.dgetrf(A)
    if info != 0:
        raise np.linalg.LinAlgError("singular matrix" if info > 0 else f"dgetrf: illegal argument {-info}")
    x, info = scipy.linalg.lapack.dgetrs(lu, piv, b)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgetrs: illegal argument {-info}")
    return x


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


@functools.cache
def _kernel_basis(m: int) -> tuple[np.ndarray, ...]:
    """What the compiled core needs of an interval's basis: nodes, barycentric weights, differentiation matrix,
    Gauss points, and the basis values and theta-derivatives at the Gauss points (m x (m + 1))."""
    x, wts = _lobatto_nodes(m), _lobatto_weights(m)
    dmat = _differentiation_matrix(x, wts)
    e_loc, d_loc = _lagrange(x, wts, _gauss_points(m))
    return tuple(np.ascontiguousarray(a) for a in (x, wts, dmat, _gauss_points(m), e_loc, d_loc))


@functools.cache
def _kernel_sample(m: int, samples: int) -> np.ndarray:
    """Basis values at ``samples`` evenly spaced points of an interval, points x (m + 1), for the compiled core."""
    return np.ascontiguousarray(_sample_basis(m, samples)[1].T)


def _bary_weights(x: np.ndarray) -> np.ndarray:
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    return 1.0 / diff.prod(axis=1)


def _differentiation_matrix(x: np.ndarray, wts: np.ndarray) -> np.ndarray:
    """D[i, j] = l_j'(x_i) of the Lagrange basis on nodes x with barycentric weights wts."""
    dmat = (wts[None, :] / wts[:, None]) / np.where(np.eye(len(x), dtype=bool), 1.0, x[:, None] - x[None, :])
    np.fill_diagonal(dmat, 0.0)
    np.fill_diagonal(dmat, -dmat.sum(axis=1))
    return dmat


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
        dmat = _differentiation_matrix(x, wts)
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


def _residual_size(s: _State, zeta: float) -> float:
    """max |r| of :func:`_residual` (compiled: :func:`~squeal_delay.orbits.collocation_kernels.residual_size`)."""
    m = s.mesh.degree
    w, v = (np.ascontiguousarray(a, dtype=float) for a in (s.w, s.v))
    return kernels.residual_size(_breaks(s.mesh), m, _kernel_basis(m), w, v, s.scalars().astype(float), float(zeta))


def _unknowns(s: _State, free: tuple[str, ...]) -> np.ndarray:
    return np.concatenate([s.w, s.v, [getattr(s, f) for f in free]])


def _with_unknowns(s: _State, free: tuple[str, ...], x: np.ndarray) -> _State:
    n = s.mesh.size
    return replace(s, w=x[:n], v=x[n : 2 * n], **{f: float(x[2 * n + i]) for i, f in enumerate(free)})


def _crossings(s: _State, level: float, samples: int = 6) -> np.ndarray:
    """Times u in [0, 1) at which w crosses ``level`` (sign changes of w - level at ``samples`` points per node
    interval), refined by Newton inside the sample interval of each, sorted (compiled:
    :func:`~squeal_delay.orbits.collocation_kernels.crossings`)."""
    m = s.mesh.degree
    coef = np.ascontiguousarray(s.w, dtype=float)
    return kernels.crossings(_breaks(s.mesh), m, _kernel_basis(m), _kernel_sample(m, samples * m), coef, float(level))


def _required_points(s: _State, levels: int = LEVELS) -> np.ndarray:
    """0 (the phase condition's point) and the switching times' images s_i + l tau / T (mod 1), l = 1..levels."""
    m = s.mesh.degree
    w = np.ascontiguousarray(s.w, dtype=float)
    basis, sample = _kernel_basis(m), _kernel_sample(m, 6 * m)
    return kernels.required_points(_breaks(s.mesh), m, basis, sample, w, float(s.eps), s.delay / s.period, levels)


def _mesh_through(points: np.ndarray, intervals: int, degree: int, counts=None) -> tuple[_Mesh, np.ndarray]:
    """A mesh with the given points as breakpoints and the gaps between them split evenly, about ``intervals``
    intervals in all; ``counts`` (intervals per gap) kept from a previous mesh with as many points."""
    counts = np.zeros(0, dtype=np.int64) if counts is None else np.asarray(counts, dtype=np.int64)
    breaks, counts = kernels.mesh_through(np.ascontiguousarray(points, dtype=float), int(intervals), counts)
    return _Mesh(breaks, degree), counts


def _breaks(mesh: _Mesh) -> np.ndarray:
    return np.ascontiguousarray(mesh.breaks, dtype=float)


def _solve(
    s: _State, zeta: float, free: tuple[str, ...], extra=None, levels: int = LEVELS, intervals=INTERVALS, max_iter=30
):
    """Newton on a fixed mesh with the scalars ``free`` as unknowns beside w and v, then the mesh moved to the new
    switching times, until they stop moving: one compiled call
    (:func:`~squeal_delay.orbits.collocation_kernels.solve`, on the equations of :func:`_residual`).

    Newton stops at LOOSE_TOL while the mesh still moves by more than LOOSE_MESH, then at NEWTON_TOL, and after
    ``max_iter`` iterations on one mesh. ``extra = (row, target)`` adds one linear equation ``row . p = target``
    over the free scalars p (the arclength condition of a continuation step); then ``free`` holds one scalar
    more than the system is square in. It does not involve w and v, so it survives a change of mesh."""
    if len(free) != 2 + (extra is not None):
        raise ValueError(f"free scalars {free} do not make the system square")
    m = s.mesh.degree
    which = np.array([_SCALARS.index(f) for f in free], dtype=np.int64)
    row, target = (np.zeros(0), 0.0) if extra is None else (np.asarray(extra[0], dtype=float), float(extra[1]))
    scalars = s.scalars().astype(float)
    tols = (NEWTON_TOL, RESIDUAL_TOL, MESH_TOL, LOOSE_TOL, LOOSE_MESH)
    try:
        status, breaks, w, v = kernels.solve(
            *(_breaks(s.mesh), m, _kernel_basis(m), _kernel_sample(m, 6 * m)),
            *(np.array(s.w, dtype=float), np.array(s.v, dtype=float), scalars, float(zeta), which, row, target),
            *(int(levels), int(intervals), int(max_iter), tols),
        )
    except np.linalg.LinAlgError:
        raise OrbitSolveError("singular Jacobian") from None
    if status != kernels.OK:
        raise OrbitSolveError(kernels.MESSAGES[status].format(max_iter=max_iter))
    return replace(s, mesh=_Mesh(breaks, m), w=w, v=v, **{f: float(scalars[i]) for i, f in enumerate(_SCALARS)})
