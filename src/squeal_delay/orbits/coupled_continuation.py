"""Branches of orbits of a model of n degrees of freedom (:mod:`.coupled_collocation`): born at the crossings of the
exact stability chart, where the linear model has a centre i omega with mode shape phi and the first contact to
open just touches its floor, and continued by pseudo-arclength (Keller) in the delay or the friction coefficient to
eps = 0, the bounded band's exact edge, where the amplitude grows without bound. A branch may also start from any
orbit (a settled run's) and be continued both ways. Where the largest non-trivial Floquet multiplier crosses the unit
circle the branch's stability changes; that point is located by the secant method along the arclength.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from squeal_delay.errors import InputError, OrbitSolveError
from squeal_delay.orbits.collocation import _lu_solve, _one_blas_thread
from squeal_delay.orbits.coupled_collocation import (
    SCALARS,
    CoupledProblem,
    CoupledState,
    _columns,
    coupled_problem,
    harmonic_state,
    residual,
    solve,
    switching_times,
    unknowns,
    with_unknowns,
)
from squeal_delay.orbits.coupled_guesses import NOT_RUN, run_orbit_state
from squeal_delay.orbits.coupled_points import CoupledOrbitPoint, check_orbit_delay, point_of
from squeal_delay.progress import Step

#: eps of a branch's first point, as a share of the eps at which its first contact just touches its floor.
BIRTH_EPS = 0.999


@dataclass(frozen=True)
class CoupledBranch:
    """A branch of orbits in continuation order, with where it was born (a crossing: its delay in s or friction
    coefficient, and frequency; None for a branch started from an orbit), the points where its stability changes
    (``changes``: points of which the largest non-trivial multiplier has modulus 1), and why it ends: ``edge``
    (eps = 0: the band's edge), ``range`` (the parameter left the range asked for), ``birth`` (no contact opens any
    more: another crossing), ``steps`` or ``failed``. ``begins`` says the same of its first point: ``birth`` for a
    branch born at a crossing, or how the way back ends for a branch continued both ways from an orbit."""

    parameter: str
    birth: float | None
    birth_freq_hz: float | None
    points: tuple[CoupledOrbitPoint, ...]
    changes: tuple[CoupledOrbitPoint, ...]
    end: str
    states: tuple = field(default=(), repr=False, compare=False)
    begins: str = "birth"

    @property
    def edges(self) -> tuple[CoupledOrbitPoint, ...]:
        """The band's edges (eps = 0) the branch ends at, at either end."""
        first = (self.points[0],) if self.begins == "edge" and self.points else ()
        return first + ((self.points[-1],) if self.end == "edge" and self.points else ())


def _tangent(s: CoupledState, pr: CoupledProblem, free, guide: np.ndarray):
    """The branch's tangent at ``s``: (scalar part, full vector), its scalar part of unit length, with
    ``guide . (scalar part)`` = 1 before scaling (the direction it keeps)."""
    m = s.y.size
    _, J = residual(s, pr)
    A = np.vstack([J[:, _columns(s, free)], np.concatenate([np.zeros(2 * m), guide])])
    rhs = np.zeros(A.shape[0])
    rhs[-1] = 1.0
    try:
        t = _lu_solve(A, rhs)
    except (np.linalg.LinAlgError, ValueError):
        raise OrbitSolveError("singular bordered Jacobian at a branch point") from None
    t = t / np.linalg.norm(t[2 * m :])
    return t[2 * m :], t


def _opens(s: CoupledState, pr: CoupledProblem) -> bool:
    return any(len(x) for x in switching_times(s, pr))


def continue_branch(
    s: CoupledState,
    pr: CoupledProblem,
    param: str,
    lo: float,
    hi: float,
    guide: np.ndarray,
    max_step: float = 0.05,
    max_steps: int = 400,
    first_step: float = 0.01,
    min_step: float = 1e-6,
    summaries: bool = True,
):
    """Pseudo-arclength continuation of the branch through ``s`` with ``param`` free (scaled units, within
    [lo, hi]), first along ``guide`` (over period, eps, param). Returns (states, points, changes, end). Without
    ``summaries`` the points carry no multipliers and no change of stability is looked for: a quick trace of where
    the branch goes."""

    def describe(st, problem):
        return point_of(st, problem, with_multipliers=summaries)

    free = ("period", "eps", param)
    states, points, changes = [s], [describe(s, pr)], []
    ts, tf = _tangent(s, pr, free, guide)
    h, end = first_step, "steps"
    while len(states) < max_steps:
        base = states[-1]
        x0 = np.array([getattr(base, f) for f in free])
        pred = with_unknowns(base, free, unknowns(base, free) + h * tf)
        if pred.eps <= 0.0:  # the edge lies within this step: solved for directly
            try:
                edge = solve(replace(base, eps=0.0), pr, ("period", param))
            except OrbitSolveError:
                h *= 0.5
                if h < min_step:
                    end = "failed"
                    break
                continue
            if lo <= getattr(edge, param) <= hi:
                states.append(edge)
                points.append(describe(edge, pr))
                end = "edge"
            else:
                end = "range"
            break
        bound = lo if getattr(pred, param) < lo else hi if getattr(pred, param) > hi else None
        if bound is not None:  # the range ends within this step: the orbit at its end, solved for directly
            try:
                last = solve(replace(base, **{param: bound}), pr)
                states.append(last)
                points.append(describe(last, pr))
            except OrbitSolveError:
                pass
            end = "range"
            break
        try:
            new = solve(pred, pr, free, extra=(ts, ts @ x0 + h))
            x1 = np.array([getattr(new, f) for f in free])
            if np.linalg.norm(x1 - x0 - h * ts) > 0.3 * h + 1e-9:
                raise OrbitSolveError("corrector moved too far")
            ts_new, tf_new = _tangent(new, pr, free, ts)
        except OrbitSolveError:
            h *= 0.5
            if h < min_step:
                end = "failed"
                break
            continue
        if not _opens(new, pr):
            end = "birth"
            break
        point = describe(new, pr)
        if summaries and (points[-1].floquet_max_abs - 1.0) * (point.floquet_max_abs - 1.0) < 0:
            found = _locate(base, ts, tf, x0, h, pr, free, points[-1])
            if found is not None:
                changes.append(found)
        states.append(new)
        points.append(point)
        ts, tf = ts_new, tf_new
        h = min(1.5 * h, max_step)
    return states, points, changes, end


def _locate(base, ts, tf, x0, h, pr, free, first) -> CoupledOrbitPoint | None:
    """The point within a step where the largest non-trivial multiplier crosses the unit circle (Illinois)."""

    def at(step):
        pred = with_unknowns(base, free, unknowns(base, free) + step * tf)
        return point_of(solve(pred, pr, free, extra=(ts, ts @ x0 + step)), pr)

    a, fa = 0.0, first.floquet_max_abs - 1.0
    b = h
    try:
        best = at(b)
    except OrbitSolveError:
        return None
    fb = best.floquet_max_abs - 1.0
    side = 0
    for _ in range(40):
        if fa == fb:
            break
        c = b - fb * (b - a) / (fb - fa)
        try:
            best = at(c)
        except OrbitSolveError:
            return None
        fc = best.floquet_max_abs - 1.0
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
    return best


def birth_state(model, pr: CoupledProblem, mu: float, delay_s: float, omega_rad_s: float, free_param: str):
    """The first orbit of a branch born where the linear model has the centre i omega at ``delay_s``: its mode
    shape, scaled so that the first contact to open just touches, and eps a little below that, the parameter
    ``free_param`` free."""
    from squeal_delay.stability.coupled import _null_space

    _, right, _ = _null_space(model, 1j * omega_rad_s, delay_s)
    phi = right[:, 0]
    lead = complex(phi @ pr.normals[0])
    touch = max(abs(complex(phi @ nc)) / abs(lead) / r for nc, r in zip(pr.normals, pr.ratios))
    period = pr.omega_s * 2 * math.pi / omega_rad_s
    s = harmonic_state(phi, period, BIRTH_EPS * touch, pr.omega_s * delay_s, mu, pr)
    return solve(s, pr, ("period", free_param))


def births_in_delay(model, stop_s: float) -> list[tuple[float, float]]:
    """(delay_s, omega_rad_s) of every crossing of the exact chart in (0, stop_s]."""
    from squeal_delay.stability.coupled import analyse_coupled

    return sorted({(c.delay_s, c.omega_rad_s) for c in analyse_coupled(model, stop_s).crossings if c.delay_s > 0})


@_one_blas_thread
def delay_branches(
    model_file,
    start_s: float,
    stop_s: float,
    through_s: float | None = None,
    max_step: float = 0.05,
    progress=None,
    summaries: bool = True,
    through_state=NOT_RUN,
) -> list[CoupledBranch]:
    """Every branch of orbits in delay, at the model file's friction coefficient, that passes through
    [start_s, stop_s] (s): those born at the crossings in (0, 1.5 stop_s], and with ``through_s`` the branch through
    the orbit a run settles on at that delay (continued both ways; left out where it is one of the others). Each
    point carries its Floquet multipliers (unless ``summaries`` is false). ``through_state``: what
    :func:`run_orbit_state` gave at ``through_s`` already, if the caller ran it (the run is then not repeated)."""
    if not (math.isfinite(start_s) and math.isfinite(stop_s) and 0 < start_s < stop_s):
        raise InputError(f"need 0 < start < stop, got {start_s!r}, {stop_s!r}", parameter="stop_s")
    model = model_file.model
    check_orbit_delay(model, stop_s, parameter="stop_s")
    pr, mu = coupled_problem(model, model_file.contacts, model_file.friction)
    reach = 1.5 * stop_s
    births = births_in_delay(model, reach)
    out = []
    for i, (tau, omega) in enumerate(births, start=1):
        if any(_ends_at(b, tau, omega) for b in out):  # traced already, from its other end
            continue
        out.append(_branch_from_birth(model, pr, mu, tau, omega, 0.5 * start_s, reach, max_step, summaries))
        if progress is not None:
            b = out[-1]
            progress(Step(f"branch {i}/{len(births)} born at tau = {tau:.9g} s: {len(b.points)} orbits, ends: {b.end}",
                          i, len(births)))  # fmt: skip
    out = [b for b in out if any(start_s <= p.delay_s <= stop_s for p in b.points) or _spans(b, start_s)]
    if through_s is not None:
        check_orbit_delay(model, through_s, parameter="through_s")
        state = run_orbit_state(model_file, through_s) if through_state is NOT_RUN else through_state
        if state is not None and not any(_on(b, state, pr) for b in out):
            out.append(_both_ways(state, pr, "delay", 0.5 * start_s * pr.omega_s, reach * pr.omega_s, max_step))
    return out


def _ends_at(branch: CoupledBranch, delay_s: float, omega_rad_s: float, tol: float = 0.02) -> bool:
    """Whether ``branch`` came back to a crossing at (delay_s, omega): its last orbit lies within ``tol`` of it in
    delay and frequency (a branch joining two crossings is traced once, from the first)."""
    if branch.end != "birth" or not branch.points:
        return False
    last = branch.points[-1]
    f = omega_rad_s / (2 * math.pi)
    return abs(last.delay_s - delay_s) <= tol * delay_s and abs(last.freq_hz - f) <= tol * f


def _on(branch: CoupledBranch, state: CoupledState, pr: CoupledProblem, tol: float = 1e-4) -> bool:
    """Whether the orbit ``state`` lies on ``branch``: between two of its points at the orbit's delay, whose
    period and eps interpolate to the orbit's within ``tol`` (relative)."""
    for a, b in zip(branch.states[:-1], branch.states[1:]):
        if (a.delay - state.delay) * (b.delay - state.delay) <= 0 and a.delay != b.delay:
            w = (state.delay - a.delay) / (b.delay - a.delay)
            period = a.period + w * (b.period - a.period)
            eps = a.eps + w * (b.eps - a.eps)
            if abs(period - state.period) <= tol * state.period and abs(eps - state.eps) <= tol * max(state.eps, 1e-9):
                return True
    return False


def _both_ways(state, pr, param, lo, hi, max_step) -> CoupledBranch:
    """The branch through ``state`` continued in ``param`` towards smaller values and towards larger, joined in
    ascending order of the way it was traced."""
    ways = [continue_branch(state, pr, param, lo, hi, np.array([0.0, 0.0, sign]), max_step) for sign in (-1.0, 1.0)]
    (s_dn, p_dn, c_dn, e_dn), (s_up, p_up, c_up, e_up) = ways
    states = tuple(s_dn[::-1]) + tuple(s_up[1:])
    points = tuple(p_dn[::-1]) + tuple(p_up[1:])
    return CoupledBranch(param, None, None, points, tuple(c_dn[::-1]) + tuple(c_up), e_up, states, e_dn)


@_one_blas_thread
def friction_branches(
    model_file, delay_s: float, start: float, stop: float, max_step: float = 0.05, progress=None
) -> list[CoupledBranch]:
    """The branch of orbits over the friction coefficient in [start, stop] at ``delay_s`` (s) through the orbit a
    run settles on at the model file's own mu, continued both ways (a list of one branch; empty where the run does
    not settle there)."""
    if not (math.isfinite(start) and math.isfinite(stop) and 0 <= start < stop):
        raise InputError(f"need 0 <= start < stop, got {start!r}, {stop!r}", parameter="param")
    model = model_file.model
    check_orbit_delay(model, delay_s)
    pr, mu = coupled_problem(model, model_file.contacts, model_file.friction)
    if not start <= mu <= stop:
        raise InputError(f"the range must hold the model file's own mu = {mu:g}", parameter="param")
    state = run_orbit_state(model_file, delay_s)
    if state is None:
        return []
    if progress is not None:
        progress(f"orbit at mu = {mu:g}: continuing it both ways")
    return [_both_ways(state, pr, "friction", start, stop, max_step)]


def _spans(branch: CoupledBranch, delay_s: float) -> bool:
    taus = [p.delay_s for p in branch.points]
    return bool(taus) and min(taus) <= delay_s <= max(taus)


def _branch_from_birth(model, pr, mu, tau, omega, lo_s, reach_s, max_step, summaries=True) -> CoupledBranch:
    try:
        s = birth_state(model, pr, mu, tau, omega, "delay")
    except OrbitSolveError:
        return CoupledBranch("delay", tau, omega / (2 * math.pi), (), (), "failed")
    guide = np.array([0.0, -1.0, 0.0])  # eps decreasing: away from the birth
    lo, hi = lo_s * pr.omega_s, reach_s * pr.omega_s
    states, points, changes, end = continue_branch(s, pr, "delay", lo, hi, guide, max_step, summaries=summaries)
    return CoupledBranch("delay", tau, omega / (2 * math.pi), tuple(points), tuple(changes), end, tuple(states))


def orbit_at_delay(model_file, delay_s: float) -> CoupledState | None:
    """The orbit at ``delay_s`` on the branches born at the crossings (:func:`delay_branches`): the stable one if
    there is one, else the least unstable, None if no branch reaches this delay."""
    pr, _ = coupled_problem(model_file.model, model_file.contacts, model_file.friction)
    found = []
    for b in delay_branches(model_file, 0.5 * delay_s, delay_s, max_step=0.1, summaries=False):  # no run settled
        for a, c in zip(b.states[:-1], b.states[1:]):
            ta, tc = a.delay / pr.omega_s, c.delay / pr.omega_s
            if (ta - delay_s) * (tc - delay_s) <= 0 and a.eps > 0:
                try:
                    found.append(solve(replace(a, delay=pr.omega_s * delay_s), pr))
                except OrbitSolveError:
                    pass
    if not found:
        return None
    points = [point_of(s, pr) for s in found]
    best = min(range(len(found)), key=lambda i: (not points[i].stable, points[i].floquet_max_abs))
    return found[best]


#: Columns of :func:`coupled_branch_rows` before the per-DOF and per-contact ones.
COUPLED_BRANCH_COLUMNS = ("branch", "delay_s", "friction_coefficient", "period_s", "freq_hz", "eps", "floquet_max_abs",
                          "stable")  # fmt: skip


def coupled_branch_rows(branches, dof_names, contact_names) -> list[dict]:
    """One row per orbit of ``branches``: the :data:`COUPLED_BRANCH_COLUMNS`, then ``amplitude_<dof>_m`` per degree
    of freedom and ``open_fraction_<contact>`` per contact."""
    rows = []
    for i, b in enumerate(branches, start=1):
        for p in b.points:
            row = {"branch": i, "delay_s": p.delay_s, "friction_coefficient": p.friction_coefficient,
                   "period_s": p.period_s, "freq_hz": p.freq_hz, "eps": p.eps, "floquet_max_abs": p.floquet_max_abs,
                   "stable": p.stable}  # fmt: skip
            row.update({f"amplitude_{n}_m": a for n, a in zip(dof_names, p.amplitude_m)})
            row.update({f"open_fraction_{c}": f for c, f in zip(contact_names, p.open_fraction)})
            rows.append(row)
    return rows


__all__ = [
    "BIRTH_EPS",
    "COUPLED_BRANCH_COLUMNS",
    "SCALARS",
    "CoupledBranch",
    "birth_state",
    "births_in_delay",
    "friction_branches",
    "continue_branch",
    "coupled_branch_rows",
    "delay_branches",
    "orbit_at_delay",
]
