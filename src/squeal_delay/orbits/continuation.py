"""Branches of orbits: born at the crossings of the stability chart (Sec. 2.2; eps = 1) and continued by
pseudo-arclength (Keller) in tau or k_n to eps = 0, the edge of the bounded band; folds, period doublings and
tori located on the way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from squeal_delay.errors import InputError, OrbitSolveError
from squeal_delay.orbits.collocation import (
    _SCALARS,
    _lu_solve,
    _one_blas_thread,
    _residual,
    _solve,
    _State,
    _unknowns,
    _with_unknowns,
)
from squeal_delay.orbits.guesses import _critical_frequencies, _start
from squeal_delay.orbits.points import (
    MAX_DELAY_PERIODS,
    OrbitPoint,
    _Scale,
    _summary,
    check_delay_periods,
    check_orbit_coupling,
)
from squeal_delay.progress import Step
from squeal_delay.stability.direct import analyse, crossing_frequencies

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
        t = _lu_solve(A, rhs)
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


def _births_in_delay(mode, start_s: float, stop_s: float) -> list[tuple[float, float]]:
    """(delay_s, omega_rad_s) of the crossings where the branches that can reach [start_s, stop_s] are born:
    every crossing inside, and of each crossing frequency the nearest one below the range that destabilizes and
    the nearest one above that restabilizes (a branch lies on the unstable side of its birth, and ends before
    the next crossing of its frequency)."""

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
