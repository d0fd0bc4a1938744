"""Time-domain simulation of Eq. (1), linear and with contact separation (paper Sec. 4.1, 4.2).

The paper integrates Eq. (1) in Simulink with the fixed-step ode4 solver (classical Runge-Kutta,
dt = 1e-5 s), a Transport Delay block and an excitation made of two steps (Sec. 4.1, Fig. 11), then
adds contact separation (Sec. 4.2.1, Fig. 15) and a delay that changes with time (Sec. 4.2.2, Fig. 18).
This engine integrates

    x'' + 2 n x' + omega_n^2 x = f(t) + p(t)

with classical RK4 at a fixed step, the state (x, v = x') stored at every step. The delayed
displacement x(t - tau(t)) is needed at every RK stage; it is interpolated from the stored history:

* ``history="hermite"`` (default): cubic Hermite interpolation of x using the stored x and v on the
  step that contains the delayed time. The interpolation error is O(dt^4), so the scheme keeps
  fourth order.
* ``history="linear"``: linear interpolation of x, as Simulink's Transport Delay block does with its
  buffer of major-step inputs; the scheme is then second order. This reproduces the paper's set-up.

History before t = 0 is zero, as is the state at t = 0. The feedback is ``f = k_n x(t - tau)`` for the
linear model, and with contact separation

    N(t) = max(N0 + kappa x(t), 0),  F(t) = mu N(t - tau),  f = (F - mu N0) / m = max(k_n x(t - tau), -mu N0 / m)

with kappa = k_n m / mu (the model stated in the issue; the paper only says friction vanishes when the
normal force unloads to zero). The excitation p is a rectangular acceleration pulse (two steps) or, for
convergence studies, a smooth bump of the same amplitude, start and width.

The stepping runs in one compiled (numba) call (:mod:`squeal_delay.simulation.engine`,
:mod:`squeal_delay.simulation.batched`,
imported only when a run is integrated); nothing is done in Python per step.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.progress import Step
from squeal_delay.simulation.inputs import (
    PULSE_SHAPES,
    ContactSeparation,
    DelaySchedule,
    Excitation,
    check_delay,
    check_output_spacing,
    check_pulse,
    check_resolved,
    check_run_size,
)

__all__ = [
    "HISTORY_KINDS",
    "SCHEMES",
    "SimulationResult",
    "simulate",
    "simulate_ensemble",
    "STATUS",
    "simulate_summaries",
    "watch_run",
]


HISTORY_KINDS = {"hermite": 0, "linear": 1}


#: Integration schemes and the history interpolants each takes (the first is its default).
SCHEMES = {"rk4": ("hermite", "linear"), "rk6": ("quintic",)}


@dataclass(frozen=True)
class SimulationResult:
    """Dense output at every step. ``normal_force_N`` is None without contact separation."""

    t_s: np.ndarray
    x_m: np.ndarray
    v_m_s: np.ndarray
    a_m_s2: np.ndarray
    normal_force_N: np.ndarray | None = None
    settings: dict = field(default_factory=dict)

    @property
    def overflow_index(self) -> int | None:
        """The first step whose state is not finite (the response grew past the floating-point range), or None."""
        bad = ~(np.isfinite(self.x_m) & np.isfinite(self.v_m_s) & np.isfinite(self.a_m_s2))
        return int(np.argmax(bad)) if bad.any() else None

    def before_overflow(self) -> SimulationResult:
        """The run up to (not including) :attr:`overflow_index`; the run itself if it stayed finite."""
        k = self.overflow_index
        if k is None:
            return self
        cut = {name: getattr(self, name)[:k] for name in ("t_s", "x_m", "v_m_s", "a_m_s2")}
        normal = None if self.normal_force_N is None else self.normal_force_N[:k]
        return SimulationResult(**cut, normal_force_N=normal, settings=dict(self.settings, overflow_step=k))

    def require_finite(self) -> SimulationResult:
        """The run itself, or a ValueError saying when its response passed the floating-point range."""
        k = self.overflow_index
        if k is not None:
            raise InputError(
                f"the response grew past the floating-point range at t = {self.t_s[k]:.6g} s: the mode is unstable "
                "at this delay for this long; shorten the run or change the delay",
                parameter="duration_s",
            )
        return self

    def columns(self) -> dict[str, np.ndarray]:
        """The output columns by name (``t_s, x_m, v_m_s, a_m_s2`` and ``normal_force_N`` if present)."""
        out = {"t_s": self.t_s, "x_m": self.x_m, "v_m_s": self.v_m_s, "a_m_s2": self.a_m_s2}
        if self.normal_force_N is not None:
            out["normal_force_N"] = self.normal_force_N
        return out


def _steps_done(x) -> int:
    """How many steps of a run in progress are done: ``x`` starts all NaN and the engine fills it in order (a
    run that overflows to NaN stops the count there; the final result is unaffected)."""
    lo, hi = 0, len(x)  # x[:lo] known filled, x[hi:] not yet
    while lo < hi:
        mid = (lo + hi) // 2
        if math.isnan(x[mid]):
            hi = mid
        else:
            lo = mid + 1
    return max(lo - 1, 0)


def watch_run(run, x, steps: int, progress) -> None:
    """Run the compiled ``run`` (which releases the GIL) in a thread, reporting its steps to ``progress``."""
    import threading

    failure: list[BaseException] = []

    def work():
        try:
            run()
        except BaseException as err:  # handed to the caller's thread
            failure.append(err)

    worker = threading.Thread(target=work, name="squeal-delay-run", daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(0.2)
        n = steps if not worker.is_alive() else _steps_done(x)
        progress(Step(f"{n} of {steps} steps", n, steps))
    if failure:
        raise failure[0]


def simulate(
    mode: ModeParameters,
    delay: float | DelaySchedule,
    duration_s: float,
    dt_s: float,
    history: str,
    excitation: Excitation,
    contact: ContactSeparation | None = None,
    scheme: str = "rk4",
    progress=None,
    output_dt_s: float | None = None,
) -> SimulationResult:
    """Integrate Eq. (1) (or its contact-separation form) from rest for ``duration_s`` seconds.

    ``delay`` is a constant delay (s) or a :class:`DelaySchedule`; it must be >= ``dt_s`` throughout.
    ``scheme`` is ``"rk4"`` (classical RK4, the paper's ode4, with ``history`` ``"hermite"`` or ``"linear"``) or
    ``"rk6"`` (Butcher's sixth-order method with ``history="quintic"``: quintic Hermite interpolation of x, v and
    a, so that the order holds; :mod:`squeal_delay.simulation.engine`).
    Returns the state and the acceleration at every step, t = 0, dt, ..., and N(t) with contact separation.
    ``progress``, if given, is called about five times a second with a :class:`squeal_delay.progress.Step`
    counting the steps done (the compiled run goes on in a thread; the numbers are the same either way).
    ``output_dt_s``, if given, returns the run at t = 0, output_dt_s, 2 output_dt_s, ... instead of at its steps,
    read off the scheme's own history interpolant in compiled code (quintic Hermite for RK6 and cubic Hermite
    for RK4, so that x keeps the scheme's order between steps; linear for the linear history). A step coarser than
    the output spacing then costs only the interpolation per output value.
    """
    if scheme not in SCHEMES:
        raise InputError(f"scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}", parameter="scheme")
    if history not in SCHEMES[scheme]:
        raise InputError(
            f"history must be {' or '.join(SCHEMES[scheme])} with scheme {scheme}, got {history!r} "
            "(rk4 takes hermite or linear, rk6 quintic)",
            parameter="history",
        )
    steps = check_run_size(dt_s, duration_s)
    outputs = None if output_dt_s is None else check_output_spacing(output_dt_s, steps * dt_s)
    schedule = delay if isinstance(delay, DelaySchedule) else DelaySchedule.constant(delay)
    check_delay(schedule, dt_s)
    check_resolved(ModeArrays.of(mode), dt_s, scheme)
    check_pulse(excitation, dt_s, duration_s)
    floor = contact.friction_floor_m_s2 if contact is not None else -math.inf
    if schedule.is_constant:  # one knot: the engine reads the history at fixed offsets
        schedule = DelaySchedule.constant(schedule.delays_s[0])
    x = np.empty(steps + 1) if progress is None else np.full(steps + 1, np.nan)
    v = np.empty(steps + 1)
    a = np.empty(steps + 1)
    a_end = np.empty(steps + 1 if scheme == "rk6" else 1)  # RK6's one-sided x'' at each step's end
    from squeal_delay.simulation.engine import _dense_output, _integrate, _integrate6

    common = (
        steps,
        float(dt_s),
        mode.natural_frequency_rad_s**2,
        2.0 * mode.damping_rate_1_s,
        mode.coupling_per_s2,
        floor,
        np.asarray(schedule.times_s),
        np.asarray(schedule.delays_s),
    )
    pulse = (excitation.amplitude_m_s2, excitation.start_s, excitation.width_s, PULSE_SHAPES[excitation.shape])
    if scheme == "rk6":
        run = functools.partial(_integrate6, *common, *pulse, x, v, a, a_end)
    else:
        run = functools.partial(_integrate, *common, HISTORY_KINDS[history], *pulse, x, v, a)
    if progress is None:
        run()
    else:
        watch_run(run, x, steps, progress)
    settings = {"dt_s": dt_s, "history": history, "steps": steps, "scheme": scheme}
    t = np.arange(steps + 1) * dt_s
    if outputs is not None:
        t = np.arange(outputs) * output_dt_s
        every = round(output_dt_s / dt_s)
        if every >= 1 and abs(output_dt_s / dt_s - every) < 1e-9:  # every k-th step: the steps themselves
            x, v, a = x[::every][:outputs], v[::every][:outputs], a[::every][:outputs]
        else:
            x_out, v_out, a_out = np.empty(outputs), np.empty(outputs), np.empty(outputs)
            kind = 2 if scheme == "rk6" else HISTORY_KINDS[history]
            _dense_output(x, v, a, a_end, float(dt_s), float(output_dt_s), kind, x_out, v_out, a_out)
            x, v, a = x_out, v_out, a_out
        settings["output_dt_s"] = output_dt_s
    normal = None
    if contact is not None:
        normal = np.maximum(contact.normal_force_N + contact.contact_stiffness_N_m(mode) * x, 0.0)
    return SimulationResult(t, x, v, a, normal, settings)


def simulate_ensemble(
    modes: ModeArrays,
    delays_s,
    duration_s: float,
    dt_s: float,
    history: str,
    excitation: Excitation,
    friction_floors_m_s2=None,
) -> np.ndarray:
    """Displacements (m) of many runs in one compiled call: one row per mode of the 1-D ``modes``.

    ``delays_s`` (and, for contact separation, ``friction_floors_m_s2``, each run's -mu N0 / m from
    :attr:`ContactSeparation.friction_floor_m_s2`; None for linear runs) hold one value per mode. The runs share
    duration, step, history kind and the excitation. Returns an array of shape (len(modes), steps + 1).
    """
    modes = modes.atleast_1d()
    count = len(modes)
    steps = check_run_size(dt_s, duration_s, arrays=count)
    delays = np.asarray(delays_s, dtype=float)
    if delays.shape != (count,):
        raise InputError(
            f"delays_s must have one delay per mode ({count}), got shape {delays.shape}", parameter="delays_s"
        )
    check_delay(DelaySchedule((0.0,), (float(delays.min()),)), dt_s)
    check_resolved(modes, dt_s)
    if history not in HISTORY_KINDS:
        raise InputError(f"history must be one of {', '.join(HISTORY_KINDS)}, got {history!r}", parameter="history")
    if friction_floors_m_s2 is None:
        floor = np.full(count, -np.inf)
    else:
        floor = np.asarray(friction_floors_m_s2, dtype=float)
        if floor.shape != (count,):
            raise InputError(
                f"friction_floors_m_s2 must have one value per mode ({count}), got shape {floor.shape}",
                parameter="friction_floors_m_s2",
            )
    amp = np.full(count, excitation.amplitude_m_s2)
    out = np.empty((count, steps + 1))
    if history == "hermite":
        from squeal_delay.simulation.batched import ensemble_batched

        ensemble_batched(
            steps,
            float(dt_s),
            np.ascontiguousarray(modes.omega_n_sq),
            np.ascontiguousarray(2.0 * modes.damping_rate_1_s),
            np.ascontiguousarray(modes.coupling_per_s2),
            floor,
            np.ascontiguousarray(delays),
            amp,
            excitation.start_s,
            excitation.width_s,
            PULSE_SHAPES[excitation.shape],
            out,
        )
        return out
    from squeal_delay.simulation.engine import _integrate_many

    _integrate_many(
        steps,
        float(dt_s),
        np.ascontiguousarray(modes.omega_n_sq),
        np.ascontiguousarray(2.0 * modes.damping_rate_1_s),
        np.ascontiguousarray(modes.coupling_per_s2),
        floor,
        delays,
        HISTORY_KINDS[history],
        amp,
        excitation.start_s,
        excitation.width_s,
        PULSE_SHAPES[excitation.shape],
        out,
    )
    return out


#: Status codes of :func:`simulate_summaries`.
STATUS = {0: "not simulated", 1: "bounded", 2: "unbounded", 3: "decayed", 4: "not settled"}


def simulate_summaries(
    modes: ModeArrays,
    floor,
    delays_s,
    durations_s,
    dt_s: float,
    excitation: Excitation,
    x_bound_m,
    window_s: float = 0.005,
    tol: float = 1e-3,
    kernel: str = "batched",
) -> dict[str, np.ndarray]:
    """Many contact-separation runs (rectangular pulse, Hermite history) in one compiled call, statistics only.

    Per run (one per element of the 1-D ``modes``): the mode, the friction floor -mu N0/m (m/s^2), the
    delay (s), the longest duration (s; 0 = do not simulate) and the bound |x| <= ``x_bound_m`` past which it is
    unbounded. A run stops as soon as the peak |x| of four successive windows of ``window_s`` agree within
    ``tol`` (bounded), |x| passes the bound (unbounded) or the level falls below 1e-9 of its peak (decayed).

    Returns arrays: ``status`` (codes in :data:`STATUS`), ``amplitude_m`` (peak |x| of the last window; for
    unbounded or decayed runs the largest |x| seen), ``freq_hz`` (upward zero crossings over the last window),
    ``asymmetry`` (largest positive over largest negative x in the last window), ``t_bounded_s`` (end of the first
    window reaching 90% of the final amplitude), ``t_end_s`` (simulated time).

    ``kernel="batched"`` (default) steps the runs in SIMD batches across threads, longest first, each thread
    taking the next run when one of its runs stops (:mod:`squeal_delay.simulation.batched`); ``"scalar"`` is the
    one-run-per-thread kernel it replaced, kept as its reference. They agree to rounding (see that module).
    """
    modes = modes.atleast_1d()
    wn2 = np.ascontiguousarray(modes.omega_n_sq)
    two_n = np.ascontiguousarray(2.0 * modes.damping_rate_1_s)
    kn = np.ascontiguousarray(modes.coupling_per_s2)
    arrays = [np.ascontiguousarray(a, dtype=float) for a in (floor, delays_s, durations_s, x_bound_m)]
    floor, delays, durations, bound = np.broadcast_arrays(*arrays)
    floor, delays, durations, bound = (np.ascontiguousarray(a) for a in (floor, delays, durations, bound))
    if delays.shape != wn2.shape:
        raise InputError(
            f"need one delay, duration, floor and bound per mode ({len(wn2)}), got shape {delays.shape}",
            parameter="delays_s",
        )
    if np.any(delays[durations > 0] < dt_s * (1 - 1e-12)):
        raise InputError(
            f"every simulated delay must be at least the time step dt_s ({dt_s!r} s)", parameter="delays_s"
        )
    if np.any(durations > 0):
        check_resolved(modes[durations > 0], dt_s)
    max_steps = np.round(durations / dt_s).astype(np.int64)
    window = max(int(round(window_s / dt_s)), 1)
    out = np.zeros((len(wn2), 6))
    amp = np.full(len(wn2), excitation.amplitude_m_s2)
    if kernel not in ("batched", "scalar"):
        raise InputError(f"kernel must be batched or scalar, got {kernel!r}", parameter="kernel")
    if kernel == "batched":
        out[:, 1:] = np.nan  # rows not simulated keep status 0 and NaN
        from squeal_delay.simulation.batched import summaries_batched

        summaries_batched(
            max_steps,
            float(dt_s),
            wn2,
            two_n,
            kn,
            floor,
            delays,
            amp,
            excitation.start_s,
            excitation.width_s,
            window,
            bound,
            tol,
            out,
        )
    else:
        from squeal_delay.simulation.engine import _summaries

        _summaries(
            max_steps,
            float(dt_s),
            wn2,
            two_n,
            kn,
            floor,
            delays,
            amp,
            excitation.start_s,
            excitation.width_s,
            window,
            bound,
            tol,
            out,
        )
    names = ("status", "amplitude_m", "freq_hz", "asymmetry", "t_bounded_s", "t_end_s")
    result = {name: out[:, i] for i, name in enumerate(names)}
    result["status"] = out[:, 0].astype(np.int64)
    return result
