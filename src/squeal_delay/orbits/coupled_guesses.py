"""First guesses for the collocation of a coupled orbit (:mod:`.coupled_collocation`): a run with contact
separation that has settled on its cycle, its last period resampled and scaled to (Q)."""

from __future__ import annotations

import math

import numpy as np

from squeal_delay.errors import OrbitSolveError
from squeal_delay.orbits.coupled_collocation import CoupledState, coupled_problem, solve, state_from_samples
from squeal_delay.orbits.coupled_points import point_of
from squeal_delay.simulation.coupled import coupled_simulate, largest_coupled_step_s
from squeal_delay.simulation.inputs import MAX_STORED_VALUES

#: Steps per period of the rightmost root in the runs that make the first guess.
#: "run_orbit_state was not called": a caller that ran it passes its result (None included) on instead.
NOT_RUN = object()

RUN_STEPS_PER_PERIOD = 200

#: A run has settled when the first contact's largest normal displacement over the last ten periods and over
#: the ten before agree to this (relative).
RUN_SETTLED = 1e-3

#: The runs' lengths, as factors of the first (40 e-folds of the rightmost root's growth, at least 400 periods):
#: a longer run is tried when the orbit found from a shorter one is unstable, or when it has not settled.
RUN_FACTORS = (1.0, 4.0, 16.0)


def _rightmost(model, delay_s: float) -> complex:
    from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots

    return complex(coupled_rightmost_roots(model, delay_s, 1)[0].value)


def settled_run(model, contacts, delay_s: float, root: complex, factor: float = 1.0, progress=None):
    """A run with contact separation from a constant history that opens the first contact: (t_s, x_m, v_m_s,
    settled, longest). Its step is a :data:`RUN_STEPS_PER_PERIOD`-th of the rightmost root's period (and at most
    the delay); its length ``factor`` times 40 e-folds of that root's growth and at least 400 periods, clipped to
    the longest run ``coupled_simulate`` stores (``longest`` says whether it was)."""
    period = 2 * math.pi / abs(root.imag)
    dt = min(period / RUN_STEPS_PER_PERIOD, delay_s, 0.5 * largest_coupled_step_s(model, "rk6"))
    first = contacts[0]
    normal = np.asarray(first.normal)
    x0 = 2.0 * (first.preload_N / first.stiffness_N_per_m) * normal / (normal @ normal)
    duration = factor * max(40.0 / root.real, 400 * period)
    most = 0.99 * MAX_STORED_VALUES / (4 * model.dof) * dt
    longest = duration >= most
    run = coupled_simulate(model, delay_s, min(duration, most), dt, None, "rk6", contacts=contacts,
                           initial_displacement_m=x0, progress=progress)  # fmt: skip
    u = run.x_m @ normal
    if not np.all(np.isfinite(u)) or np.max(np.abs(u)) > 1e6 * abs(x0 @ normal):
        return run.t_s, run.x_m, run.v_m_s, False, longest
    window = int(round(10 * period / dt))
    last, before = np.max(u[-window:]), np.max(u[-2 * window : -window])
    return run.t_s, run.x_m, run.v_m_s, bool(abs(last - before) <= RUN_SETTLED * abs(last)), longest


def state_from_run(t, x, v, pr, delay_s: float, friction: float, samples: int = 256) -> CoupledState:
    """The last full period of a settled run (t_s, x_m, v_m_s) as a first guess for (Q): its period from the
    upward crossings of the first contact's mid level over the last twenty, t = 0 at that contact's largest normal
    displacement in the last period but one."""
    normal = pr.normals[0]
    u = x @ normal
    tail = t > t[-1] - 0.5 * (t[-1] - t[0])
    mid = 0.5 * (u[tail].max() + u[tail].min())
    f = u - mid
    up = np.flatnonzero((f[:-1] < 0) & (f[1:] >= 0))
    if len(up) < 4:
        raise OrbitSolveError("the run does not oscillate")
    tc = t[up] - f[up] * (t[up + 1] - t[up]) / (f[up + 1] - f[up])
    tc = tc[-21:]
    period = float((tc[-1] - tc[0]) / (len(tc) - 1))
    window = (t >= t[-1] - 2 * period) & (t < t[-1] - period)
    i = int(np.flatnonzero(window)[np.argmax(u[window])])
    t0 = t[i]
    ts = t0 + period * np.arange(samples) / samples
    xs = np.stack([np.interp(ts, t, x[:, k]) for k in range(x.shape[1])], axis=1)
    vs = np.stack([np.interp(ts, t, v[:, k]) for k in range(v.shape[1])], axis=1)
    scale = float(u[i])
    if not scale > 0:
        raise OrbitSolveError("the first contact is never compressed on the run's cycle")
    y = xs / scale
    yu = vs * period / scale
    return state_from_samples(
        np.arange(samples) / samples, y, yu, pr.omega_s * period, pr.floor_m / scale, pr.omega_s * delay_s, friction,
        pr,
    )  # fmt: skip


def run_orbit_state(model_file, delay_s: float, progress=None) -> CoupledState | None:
    """The orbit a run with contact separation settles on at ``delay_s`` (s), solved by collocation from the run:
    runs of :data:`RUN_FACTORS` times the first length until one has settled on a stable orbit. A run can pass
    near an unstable orbit slowly and seem settled (a multiplier of 1.0003 drifts by 0.3 % in ten periods): that
    orbit is returned when no longer run settles on a stable one. None where no run settles or every solve fails."""
    model, contacts = model_file.model, tuple(model_file.contacts)
    pr, mu = coupled_problem(model, contacts, model_file.friction)
    root = _rightmost(model, delay_s)
    unstable = None
    for factor in RUN_FACTORS:
        t, x, v, settled, longest = settled_run(model, contacts, delay_s, root, factor, progress)
        if settled:
            try:
                state = solve(state_from_run(t, x, v, pr, delay_s, mu), pr)
            except OrbitSolveError:
                state = None
            if state is not None:
                if point_of(state, pr).stable:
                    return state
                unstable = unstable or state
        if longest:
            break
    return unstable
