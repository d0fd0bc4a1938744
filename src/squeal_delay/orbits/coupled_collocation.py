"""Orthogonal collocation of a periodic orbit of a model of n degrees of freedom with contact separation at its
contacts (beyond the paper; :mod:`squeal_delay.simulation.coupled` states the law), on a mesh through every
contact's switching times and their images a delay later. The one-mode solver's mesh and basis
(:mod:`squeal_delay.orbits.collocation`) carry over; the unknowns become vectors.

Problem (Q), with time in units of 1 / w_s (w_s the model's frequency scale) and u in [0, 1) over one period T:

``y_u = v``,
``v_u = -T c v - T^2 k y + T^2 d y_d + T^2 sum_c [a_c max(f_c - n_c . y_d, 0) + b_c max(f_c - n_c . y, 0)]``,

y_d = y(u - tau / T), with c = M^-1 C / w_s, k = M^-1 K / w_s^2 and d = M^-1 D / w_s^2 (the closed contacts'
linearization) and, for each contact, its normal direction n_c, the direction times gain of its delayed friction a_c
and of its instant friction less its normal spring b_c (per unit mass, over w_s^2), and its floor f_c = -eps r_c at
which it opens. Displacements are in units of L = (N0_1 / kappa_1) / eps: the first contact's normal displacement
n_1 . y is 1 at u = 0, where it has an extremum (n_1 . v(0) = 0), and r_c = (N0_c / kappa_c) / (N0_1 / kappa_1). So
(Q) is of order 1, eps is 1 / amplitude as for one mode, and the bounded band's edge (the amplitude grows without
bound) is eps -> 0. The friction coefficient mu enters affinely: every matrix is its value at mu = 0 plus mu times
its slope, so that a branch may be continued in mu.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from squeal_delay._lazy import lazy_module
from squeal_delay.errors import InputError, OrbitSolveError
from squeal_delay.orbits.collocation import (
    DEGREE,
    INTERVALS,
    LEVELS,
    LOOSE_MESH,
    LOOSE_TOL,
    MESH_TOL,
    NEWTON_TOL,
    RESIDUAL_TOL,
    _breaks,
    _crossings,
    _kernel_basis,
    _lu_solve,
    _Mesh,
    _mesh_through,
)
from squeal_delay.simulation.coupled import contact_rows

# the compiled assembly (numba) loads on first use, as the one-mode core does
coupled_kernels = lazy_module("squeal_delay.orbits.coupled_kernels")

#: The scalar unknowns in the order the solver keeps them: period, 1 / amplitude, delay, friction coefficient.
SCALARS = ("period", "eps", "delay", "friction")


@dataclass(frozen=True)
class CoupledProblem:
    """The scaled model of (Q) (module doc): its matrices at mu = 0 and their slopes in mu, per contact its
    directions, and the conversion to SI units.

    ``c, k0, k1, d0, d1``: (n, n); ``normals, a0, a1, b0, b1``: (contacts, n); ``ratios``: r_c; ``omega_s``: w_s
    (rad/s); ``floor_m``: N0_1 / kappa_1 (m); ``friction_varies``: whether mu may be continued (the model file gives
    its friction as K_f and mu)."""

    c: np.ndarray
    k0: np.ndarray
    k1: np.ndarray
    d0: np.ndarray
    d1: np.ndarray
    normals: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    b0: np.ndarray
    b1: np.ndarray
    ratios: np.ndarray
    omega_s: float
    floor_m: float
    friction_varies: bool
    dof_names: tuple[str, ...] = ()
    contact_names: tuple[str, ...] = ()

    @property
    def dof(self) -> int:
        return self.c.shape[0]

    def at(self, mu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """k, d, a, b at friction coefficient ``mu``."""
        return self.k0 + mu * self.k1, self.d0 + mu * self.d1, self.a0 + mu * self.a1, self.b0 + mu * self.b1


def coupled_problem(model, contacts, friction=None) -> tuple[CoupledProblem, float]:
    """The scaled problem of ``model`` (:class:`squeal_delay.model.coupled.CoupledModel`) with its ``contacts``
    (:class:`squeal_delay.model.contacts.Contact`, at least one), and the friction coefficient of the model as
    given. With ``friction`` (the model file's :class:`squeal_delay.model.coupled.FrictionModel`) the problem holds
    the slopes in mu; without it mu is fixed."""
    contacts = tuple(contacts)
    if not contacts:
        raise InputError("an orbit needs a contact that may open: the model names no contacts", parameter="contacts")
    mus = {c.friction_coefficient for c in contacts}
    if len(mus) != 1:
        raise InputError("the contacts must share one friction coefficient", parameter="contacts")
    mu = float(mus.pop())
    w = model.frequency_scale_rad_s()

    def pieces(m, cs):
        rows, floor = contact_rows(m, cs)
        cm, km, dm = m._per_mass
        return cm / w, km / w**2, dm / w**2, rows, floor

    c, k, d, rows, floor = pieces(model, contacts)
    a, b = rows["delayed"] / w**2, (rows["instant"] - rows["spring"]) / w**2
    if friction is not None:
        at0 = [replace(x, friction_coefficient=0.0) for x in contacts]
        at1 = [replace(x, friction_coefficient=1.0) for x in contacts]
        _, k0, d0, rows0, _ = pieces(friction.at(0.0), at0)
        _, k1, d1, rows1, _ = pieces(friction.at(1.0), at1)
        a0, b0 = rows0["delayed"] / w**2, (rows0["instant"] - rows0["spring"]) / w**2
        a1, b1 = rows1["delayed"] / w**2, (rows1["instant"] - rows1["spring"]) / w**2
        slopes = (k1 - k0, d1 - d0, a1 - a0, b1 - b0)
        bases = (k0, d0, a0, b0)
    else:
        slopes = tuple(np.zeros_like(x) for x in (k, d, a, b))
        bases = tuple(x - mu * s for x, s in zip((k, d, a, b), slopes))
    problem = CoupledProblem(
        c,
        bases[0],
        slopes[0],
        bases[1],
        slopes[1],
        rows["normal"],
        bases[2],
        slopes[2],
        bases[3],
        slopes[3],
        floor / floor[0],
        float(w),
        float(-floor[0]),
        friction is not None,
        tuple(model.dof_names),
        tuple(x.name or f"contact{i + 1}" for i, x in enumerate(contacts)),
    )
    return problem, mu


@dataclass(frozen=True)
class CoupledState:
    """A point of (Q): displacements ``y`` and their u-derivatives ``v`` at the mesh's nodes ((N, n) each), and
    the scaled period T, eps, scaled delay and friction coefficient."""

    mesh: _Mesh
    y: np.ndarray
    v: np.ndarray
    period: float
    eps: float
    delay: float
    friction: float


def residual(s: CoupledState, pr: CoupledProblem, jacobian: bool = True):
    """The residual of (Q)'s collocation equations, phase and amplitude conditions, and its Jacobian: columns for
    y (N n), v (N n) and the scalars in :data:`SCALARS` order (compiled:
    :func:`~squeal_delay.orbits.coupled_kernels.coupled_assemble`)."""
    N, n = s.y.shape
    m = s.mesh.degree
    k, d, a, b = pr.at(s.friction)
    mats = tuple(np.ascontiguousarray(x, dtype=float) for x in (k, d, a, b, pr.c, pr.normals, pr.ratios))
    slopes = tuple(np.ascontiguousarray(x, dtype=float) for x in (pr.k1, pr.d1, pr.a1, pr.b1))
    y, v = (np.ascontiguousarray(x, dtype=float) for x in (s.y, s.v))
    scalars = np.array([getattr(s, f) for f in SCALARS], dtype=float)
    r = np.empty(2 * N * n + 2)
    J = np.empty((2 * N * n + 2, 2 * N * n + 4) if jacobian else (0, 0))
    basis = _kernel_basis(m)
    coupled_kernels.coupled_assemble(_breaks(s.mesh), m, basis, y, v, scalars, mats, slopes, jacobian, J, r)
    return r, (J if jacobian else None)


def unknowns(s: CoupledState, free: tuple[str, ...]) -> np.ndarray:
    return np.concatenate([s.y.ravel(), s.v.ravel(), [getattr(s, f) for f in free]])


def with_unknowns(s: CoupledState, free: tuple[str, ...], x: np.ndarray) -> CoupledState:
    N, n = s.y.shape
    m = N * n
    scalars = {f: float(x[2 * m + i]) for i, f in enumerate(free)}
    return replace(s, y=x[:m].reshape(N, n), v=x[m : 2 * m].reshape(N, n), **scalars)


def _columns(s: CoupledState, free: tuple[str, ...]) -> np.ndarray:
    m = s.y.size
    return np.concatenate([np.arange(2 * m), [2 * m + SCALARS.index(f) for f in free]])


def newton(
    s: CoupledState,
    pr: CoupledProblem,
    free: tuple[str, ...],
    extra=None,
    max_iter: int = 30,
    tol: float = NEWTON_TOL,
) -> CoupledState:
    """Newton's method on (Q) with the scalars ``free`` as unknowns beside y and v; ``extra = (row, target)``
    adds the linear condition ``row . p = target`` on the free scalars p (a continuation step's arclength)."""
    m = s.y.size
    cols = _columns(s, free)
    for _ in range(max_iter):
        r, J = residual(s, pr)
        # the Jacobian's free columns, and below them the arclength row if any (slices: no fancy-index copy)
        A = np.empty((J.shape[0] + (extra is not None), len(cols)))
        A[: J.shape[0], : 2 * m] = J[:, : 2 * m]
        A[: J.shape[0], 2 * m :] = J[:, cols[2 * m :]]
        if extra is not None:
            row, target = extra
            A[-1, : 2 * m] = 0.0
            A[-1, 2 * m :] = row
            r = np.concatenate([r, [row @ np.array([getattr(s, f) for f in free]) - target]])
        if A.shape[0] != A.shape[1]:
            raise ValueError(f"free scalars {free} do not make the system square")
        if np.max(np.abs(r)) < RESIDUAL_TOL * tol / NEWTON_TOL:  # converged (a mesh moved by little): no solve
            return s
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(r))):
            raise OrbitSolveError("the Newton iterate left the finite numbers")
        try:
            dx = _lu_solve(A, -r)
        except (np.linalg.LinAlgError, ValueError):
            raise OrbitSolveError("singular Jacobian") from None
        s = with_unknowns(s, free, unknowns(s, free) + dx)
        if s.period <= 0 or s.eps < -1e-9 or s.delay <= 0:
            raise OrbitSolveError("the Newton iterate left the admissible range (period > 0, eps >= 0, delay > 0)")
        if np.max(np.abs(dx)) < tol * max(1.0, float(np.max(np.abs(s.v)))):
            return s
    raise OrbitSolveError(f"Newton's method did not converge in {max_iter} iterations")


@dataclass(frozen=True)
class _Series:
    """One scalar piecewise polynomial on a mesh (what the one-mode helpers read as ``mesh`` and ``w``)."""

    mesh: _Mesh
    w: np.ndarray


def switching_times(s: CoupledState, pr: CoupledProblem) -> list[np.ndarray]:
    """Per contact, the times u in [0, 1) at which its normal displacement crosses its floor."""
    return [_crossings(_Series(s.mesh, s.y @ nc), -s.eps * r) for nc, r in zip(pr.normals, pr.ratios)]


def required_points(s: CoupledState, pr: CoupledProblem, levels: int = LEVELS) -> np.ndarray:
    """0 (the phase condition's point), and every contact's switching times s_i (where its instant terms have a
    kink) and their images s_i + l tau / T (mod 1), l = 1..levels, where the delayed terms' kinks propagate."""
    shift = s.delay / s.period
    pts = [0.0]
    for c, times in enumerate(switching_times(s, pr)):
        first = 0 if np.any(pr.b0[c]) or np.any(pr.b1[c]) else 1
        pts += [float((x + l * shift) % 1.0) for x in times for l in range(first, levels + 1)]
    pts = np.sort(np.mod(pts, 1.0))
    keep = [pts[0]]
    for p in pts[1:]:
        if p - keep[-1] > 1e-10 and 1.0 - p > 1e-10:
            keep.append(p)
    return np.array(keep)


def remesh(s: CoupledState, mesh: _Mesh) -> CoupledState:
    value, _ = s.mesh.evaluation(mesh.nodes)
    return replace(s, mesh=mesh, y=value @ s.y, v=value @ s.v)


def solve(
    s: CoupledState,
    pr: CoupledProblem,
    free: tuple[str, ...] = ("period", "eps"),
    extra=None,
    intervals: int = INTERVALS,
    levels: int = LEVELS,
) -> CoupledState:
    """Newton on a fixed mesh, then the mesh moved to the new switching times, until they stop moving."""
    counts = None
    tol = LOOSE_TOL
    for _ in range(25):
        s = newton(s, pr, free, extra, tol=tol)
        mesh, counts = _mesh_through(required_points(s, pr, levels), intervals, s.mesh.degree, counts)
        same = len(mesh.breaks) == len(s.mesh.breaks)
        moved = np.max(np.abs(mesh.breaks - s.mesh.breaks)) if same else np.inf
        if moved < MESH_TOL and tol == NEWTON_TOL:
            return s
        if moved < LOOSE_MESH:
            tol = NEWTON_TOL
        if moved >= MESH_TOL:
            s = remesh(s, mesh)
    raise OrbitSolveError("the switching times did not settle")


def state_from_samples(
    u: np.ndarray, y: np.ndarray, v: np.ndarray, period: float, eps: float, delay: float, friction: float, pr
) -> CoupledState:
    """A first guess on a mesh through its switching times: y and v ((samples, n), y_u = v) given at the evenly
    spaced times ``u`` of [0, 1) and interpolated periodically (linear: the solve corrects it)."""

    def at(nodes, values):
        ext_u = np.append(u, 1.0)
        ext = np.vstack([values, values[:1]])
        return np.stack([np.interp(nodes, ext_u, ext[:, j]) for j in range(values.shape[1])], axis=1)

    mesh, _ = _mesh_through(np.array([0.0]), INTERVALS, DEGREE)
    guess = CoupledState(mesh, at(mesh.nodes, y), at(mesh.nodes, v), period, eps, delay, friction)
    mesh, _ = _mesh_through(required_points(guess, pr), INTERVALS, DEGREE)
    return replace(guess, mesh=mesh, y=at(mesh.nodes, y), v=at(mesh.nodes, v))


def harmonic_state(
    shape: np.ndarray, period: float, eps: float, delay: float, friction: float, pr: CoupledProblem
) -> CoupledState:
    """The harmonic y = Re(phi exp(2 pi i u)) of a complex mode shape ``phi`` (n,), scaled so that n_1 . y is
    cos(2 pi u): a first guess near a crossing (where the linear model has this centre)."""
    lead = complex(shape @ pr.normals[0])
    if abs(lead) < 1e-12 * max(float(np.max(np.abs(shape))), 1e-300):
        raise OrbitSolveError("the mode does not move the first contact in its normal direction")
    phi = shape / lead
    u = np.arange(256) / 256
    z = np.exp(2j * math.pi * u)[:, None] * phi[None, :]
    return state_from_samples(u, z.real, (2j * math.pi * z).real, period, eps, delay, friction, pr)
