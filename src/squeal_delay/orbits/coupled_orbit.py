"""The squeal limit cycle of a model of n degrees of freedom at one delay (``squeal-delay coupled-orbit``): the
direct method says whether the rest state is unstable; a run with contact separation, where it settles, gives
the collocation its first guess; the branches born at the stability chart's crossings, continued to the delay,
give it the orbits a run does not settle on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from squeal_delay.orbits.collocation import _one_blas_thread
from squeal_delay.orbits.coupled_collocation import coupled_problem
from squeal_delay.orbits.coupled_continuation import orbit_at_delay
from squeal_delay.orbits.coupled_guesses import NOT_RUN, run_orbit_state
from squeal_delay.orbits.coupled_points import CoupledOrbitPoint, check_orbit_delay, point_of, waveform

#: ``status`` of :func:`coupled_periodic_orbit`.
COUPLED_ORBIT_STATUS = ("orbit", "no_orbit_equilibrium_stable", "unbounded")


@dataclass(frozen=True)
class CoupledOrbit:
    """The answer for one (model, delay): is there a squeal limit cycle, how loud on each degree of freedom, at
    what pitch.

    ``status``: ``orbit`` (``point.stable`` says whether the squeal settles on it), ``no_orbit_equilibrium_stable``
    (no unstable root: the vibration decays) or ``unbounded`` (unstable, and neither a run nor a branch of orbits
    gives an orbit at this delay). ``t_s, x_m`` is one period of the orbit ((points,) and (points, n); empty
    without one)."""

    status: str
    delay_s: float
    friction_coefficient: float
    unstable_roots: int
    dof_names: tuple[str, ...]
    contact_names: tuple[str, ...]
    point: CoupledOrbitPoint | None = None
    t_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    x_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    method: str = ""

    def as_dict(self) -> dict:
        """The keys of the one-mode ``orbit`` (its amplitudes per degree of freedom and open shares per contact)."""
        p = self.point

        def per(names, values):
            return {k: float(v) for k, v in zip(names, values)} if p else None

        out = {
            "status": self.status,
            "delay_s": self.delay_s,
            "friction_coefficient": self.friction_coefficient,
            "unstable_roots": self.unstable_roots,
            "period_s": p.period_s if p else None,
            "freq_hz": p.freq_hz if p else None,
            "amplitude_m": per(self.dof_names, p.amplitude_m) if p else None,
            "x_max_m": per(self.dof_names, p.x_max_m) if p else None,
            "x_min_m": per(self.dof_names, p.x_min_m) if p else None,
            "open_fraction": per(self.contact_names, p.open_fraction) if p else None,
            "floquet_max_abs": p.floquet_max_abs if p else None,
            "trivial_multiplier_error": p.trivial_multiplier_error if p else None,
            "stable": p.stable if p else None,
            "method": self.method,
        }
        if p:
            out["multipliers"] = [[z.real, z.imag] for z in p.multipliers[:6]]
        return out


@_one_blas_thread
def coupled_periodic_orbit(
    model_file, delay_s: float, points: int = 256, progress=None, settled=NOT_RUN
) -> CoupledOrbit:
    """The squeal limit cycle of a model file's model with contact separation at its contacts, at one delay (s)
    (module doc). ``model_file``: a :class:`squeal_delay.model.files.ModelFile` with contacts. ``settled``: what
    :func:`~squeal_delay.orbits.coupled_guesses.run_orbit_state` gave at this delay, if the caller ran it."""
    from squeal_delay.stability.coupled import analyse_coupled

    model, contacts = model_file.model, tuple(model_file.contacts)
    pr, mu = coupled_problem(model, contacts, model_file.friction)
    check_orbit_delay(model, delay_s)
    delay_s = float(delay_s)
    names = (pr.dof_names, pr.contact_names)
    count = int(analyse_coupled(model, delay_s).unstable_count(delay_s))
    if count == 0:
        return CoupledOrbit("no_orbit_equilibrium_stable", delay_s, mu, 0, *names, method="direct method")
    state = run_orbit_state(model_file, delay_s, progress) if settled is NOT_RUN else settled
    method = "collocation from a settled run with contact separation"
    if state is None:
        if progress is not None:
            progress("no settled run to start from: continuing the branches from their births")
        state = orbit_at_delay(model_file, delay_s)
        method = "collocation, continued from the births at the crossings"
    if state is None:
        return CoupledOrbit("unbounded", delay_s, mu, count, *names, method=method)
    point = point_of(state, pr)
    ts, xs = waveform(state, pr, points)
    return CoupledOrbit("orbit", delay_s, mu, count, *names, point, ts, xs, method)
