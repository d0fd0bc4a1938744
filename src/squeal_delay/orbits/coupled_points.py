"""An orbit of a model of n degrees of freedom in SI units (:mod:`.coupled_collocation`): per degree of freedom
its largest and smallest displacement, per contact the share of the period it is open, the period and the Floquet
multipliers, and one period of its waveform.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.orbits.coupled_collocation import CoupledProblem, CoupledState, _Series, switching_times
from squeal_delay.orbits.coupled_floquet import multipliers
from squeal_delay.orbits.points import _extremes


@dataclass(frozen=True)
class CoupledOrbitPoint:
    """One periodic orbit of a coupled model with contact separation, in SI units.

    Attributes
    ----------
    delay_s, friction_coefficient:
        The delay tau (s) and friction coefficient mu it belongs to.
    period_s, freq_hz:
        Period T (s) and frequency 1 / T (Hz).
    x_max_m, x_min_m, amplitude_m:
        Per degree of freedom (the model's order): the largest and smallest displacement over the period and half
        their difference (m); infinite at the band's edge (eps = 0).
    open_fraction:
        Per contact: the share of the period during which it is open (its normal force and friction gone).
    multipliers:
        Floquet multipliers, largest modulus first (the trivial one included).
    floquet_max_abs:
        Largest modulus of a multiplier other than the trivial one; the orbit is stable when it is < 1.
    trivial_multiplier_error:
        |mu_trivial - 1|, the discretization's accuracy check (0 in exact arithmetic).
    eps:
        The scaled problem's 1 / amplitude: the first contact's opening displacement over its normal displacement
        at t = 0; 0 at the band's edge.
    """

    delay_s: float
    friction_coefficient: float
    period_s: float
    freq_hz: float
    x_max_m: tuple[float, ...]
    x_min_m: tuple[float, ...]
    amplitude_m: tuple[float, ...]
    open_fraction: tuple[float, ...]
    multipliers: tuple
    floquet_max_abs: float
    trivial_multiplier_error: float
    eps: float

    @property
    def stable(self) -> bool:
        return bool(self.floquet_max_abs < 1.0)


def open_fractions(s: CoupledState, pr: CoupledProblem) -> tuple[float, ...]:
    """Per contact, the share of the period it is open (its normal displacement below its floor)."""
    out = []
    for c, switches in enumerate(switching_times(s, pr)):
        floor = -s.eps * pr.ratios[c]
        if len(switches) == 0:
            value, _ = s.mesh.evaluation(np.array([0.0]))
            out.append(float((value @ s.y @ pr.normals[c])[0] < floor))
            continue
        ends = np.append(switches, switches[0] + 1.0)
        value, _ = s.mesh.evaluation(0.5 * (ends[:-1] + ends[1:]))
        below = value @ s.y @ pr.normals[c] < floor
        out.append(float(np.sum(np.diff(ends)[below])))
    return tuple(out)


def length_m(s: CoupledState, pr: CoupledProblem) -> float:
    """L, the metres per unit of y (module doc of :mod:`.coupled_collocation`); infinite at eps = 0."""
    return pr.floor_m / s.eps if s.eps > 0 else math.inf


def point_of(s: CoupledState, pr: CoupledProblem, with_multipliers: bool = True) -> CoupledOrbitPoint:
    """The summary of the orbit ``s`` in SI units (its multipliers skipped, as NaN, without ``with_multipliers``)."""
    L = length_m(s, pr)
    hi, lo = [], []
    for k in range(pr.dof):
        top, bottom = _extremes(_Series(s.mesh, s.y[:, k]))
        if math.isfinite(L):
            hi.append(float(L * top))
            lo.append(float(L * bottom))
        else:
            hi.append(math.inf if top > 0 else -math.inf if top < 0 else 0.0)
            lo.append(-math.inf if bottom < 0 else math.inf if bottom > 0 else 0.0)
    if with_multipliers:
        mu, i = multipliers(s, pr)
        others = np.delete(mu, i)
        largest = float(np.max(np.abs(others))) if len(others) else 0.0
        trivial = float(abs(mu[i] - 1.0))
    else:
        mu, largest, trivial = np.zeros(0), math.nan, math.nan
    period = s.period / pr.omega_s
    return CoupledOrbitPoint(
        delay_s=s.delay / pr.omega_s,
        friction_coefficient=float(s.friction),
        period_s=period,
        freq_hz=1.0 / period,
        x_max_m=tuple(hi),
        x_min_m=tuple(lo),
        amplitude_m=tuple(0.5 * (a - b) for a, b in zip(hi, lo)),
        open_fraction=open_fractions(s, pr),
        multipliers=tuple(complex(z) for z in mu),
        floquet_max_abs=largest,
        trivial_multiplier_error=trivial,
        eps=float(s.eps),
    )


def waveform(s: CoupledState, pr: CoupledProblem, points: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, x_m) over one period, (points,) and (points, n); t = 0 where the first contact's normal displacement
    has the extremum of the phase condition."""
    u = np.linspace(0.0, 1.0, points, endpoint=False)
    value, _ = s.mesh.evaluation(u)
    return u * s.period / pr.omega_s, length_m(s, pr) * (value @ s.y)


#: The longest delay taken, in periods of the fastest root the model may have (its root radius at the delay): the
#: monodromy operator's history grows with tau / T.
MAX_DELAY_PERIODS = 12.0


def check_orbit_delay(model, delay_s: float, parameter: str = "delay_s") -> None:
    """Refuse a delay that is not a finite number > 0, or that spans more than :data:`MAX_DELAY_PERIODS` periods
    of the model's largest root bound (the orbit solver's history grows with it)."""
    if not (isinstance(delay_s, (int, float)) and math.isfinite(delay_s) and delay_s > 0):
        raise InputError(f"{parameter} must be a finite number > 0, got {delay_s!r}", parameter=parameter)
    f_max = model.root_radius_rad_s(delay_s) / (2 * math.pi)
    if delay_s * f_max > MAX_DELAY_PERIODS:
        raise InputError(
            f"a delay of {delay_s:g} s spans {delay_s * f_max:.3g} periods of the model's fastest possible squeal "
            f"({f_max:.6g} Hz); the orbit solver takes at most {MAX_DELAY_PERIODS:g} "
            f"(delay <= {MAX_DELAY_PERIODS / f_max:.4g} s)",
            parameter=parameter,
        )
