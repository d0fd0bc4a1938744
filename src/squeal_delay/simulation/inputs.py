"""What a run of Eq. (1) is given, and the checks it must pass before it is integrated (paper Sec. 4).

The excitation pulse of Sec. 4.1 (Fig. 11), the contact-separation law of Sec. 4.2.1 (Fig. 15), the delay that
changes with time of Sec. 4.2.2 (Fig. 18), and the limits every run is checked against once, here: its stored size,
its time step against the mode's fastest rate, its pulse and its delay against the step. Each refusal is an
:class:`squeal_delay.errors.InputError` naming the parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeArrays, ModeParameters

__all__ = [
    "MAX_RATE_STEP_RK6",
    "Excitation",
    "ContactSeparation",
    "DelaySchedule",
    "parse_delay_schedule",
    "MAX_RATE_STEP",
    "MAX_STORED_VALUES",
    "check_output_spacing",
    "check_run_size",
    "largest_step_s",
    "check_resolved",
]


PULSE_SHAPES = {"rect": 0, "smooth": 1}


@dataclass(frozen=True)
class Excitation:
    """An acceleration pulse p(t) (m/s^2): ``amplitude`` from ``start_s`` for ``width_s`` seconds.

    ``shape="rect"`` is the paper's pair of steps (Sec. 4.1); the engine puts its edges on the step grid
    (rounded to the nearest step), so give start and width as multiples of the step for exact timing;
    ``shape="smooth"`` is the infinitely smooth bump ``amplitude * exp(1 - 1 / (1 - u^2))``,
    u = 2 (t - start) / width - 1, for convergence studies.
    """

    amplitude_m_s2: float
    start_s: float
    width_s: float
    shape: str = "rect"

    def __post_init__(self) -> None:
        for name in ("amplitude_m_s2", "start_s", "width_s"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"{name} must be finite, got {getattr(self, name)!r}", parameter=name)
        if self.start_s < 0:
            raise InputError(f"start_s must be >= 0, got {self.start_s!r}", parameter="start_s")
        if not self.width_s > 0:
            raise InputError(f"width_s must be > 0, got {self.width_s!r}", parameter="width_s")
        if self.shape not in PULSE_SHAPES:
            raise InputError(f"shape must be one of {', '.join(PULSE_SHAPES)}, got {self.shape!r}", parameter="shape")


@dataclass(frozen=True)
class ContactSeparation:
    """Contact separation (Sec. 4.2.1): preload ``normal_force_N``, friction coefficient, modal mass (kg).

    The paper gives the preload (50 N in Fig. 16) but not mu or m; the pipeline's values (the config schema's
    defaults) are assumptions stated in the config and the report.
    """

    normal_force_N: float
    friction_coefficient: float
    modal_mass_kg: float

    def __post_init__(self) -> None:
        for name in ("normal_force_N", "friction_coefficient", "modal_mass_kg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{name} must be a finite number > 0, got {value!r}", parameter=name)

    @property
    def friction_floor_m_s2(self) -> float:
        """The least varying friction per unit mass, -mu N0 / m (m/s^2): reached when the contact opens."""
        return -self.friction_coefficient * self.normal_force_N / self.modal_mass_kg

    def contact_stiffness_N_m(self, mode: ModeParameters) -> float:
        """kappa = k_n m / mu (N/m), so that mu kappa / m = k_n."""
        return mode.coupling_per_s2 * self.modal_mass_kg / self.friction_coefficient


@dataclass(frozen=True)
class DelaySchedule:
    """A delay tau(t) (s) piecewise linear through knots (t_i, tau_i), constant outside them."""

    times_s: tuple[float, ...]
    delays_s: tuple[float, ...]

    def __post_init__(self) -> None:
        t = np.asarray(self.times_s, dtype=float)
        d = np.asarray(self.delays_s, dtype=float)
        if t.ndim != 1 or len(t) == 0 or len(t) != len(d):
            raise InputError(
                "a delay schedule needs as many knot times as delays, at least one", parameter="delay_schedule"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(d))):
            raise InputError("delay schedule knots must be finite", parameter="delay_schedule")
        if np.any(np.diff(t) <= 0):
            raise InputError("delay schedule knot times must increase strictly", parameter="delay_schedule")
        if np.any(d <= 0):
            raise InputError("delays must be > 0", parameter="delay_schedule")
        object.__setattr__(self, "times_s", tuple(float(v) for v in t))
        object.__setattr__(self, "delays_s", tuple(float(v) for v in d))

    @classmethod
    def constant(cls, delay_s: float) -> DelaySchedule:
        return cls((0.0,), (float(delay_s),))

    @classmethod
    def ramp(cls, tau_initial_s: float, ramp_start_s: float, rate_s_per_s: float, tau_final_s: float) -> DelaySchedule:
        """tau(t): ``tau_initial_s`` until ``ramp_start_s``, then a ramp at ``rate_s_per_s`` to ``tau_final_s``, held
        (Sec. 4.2.2, Fig. 19). The rate's sign must lead from the initial to the final delay."""
        if rate_s_per_s == 0 or (tau_final_s - tau_initial_s) / rate_s_per_s <= 0:
            raise InputError(
                "the ramp rate must be nonzero and lead from tau_initial_s to tau_final_s", parameter="rate_s_per_s"
            )
        end = ramp_start_s + (tau_final_s - tau_initial_s) / rate_s_per_s
        return cls((0.0, ramp_start_s, end), (tau_initial_s, tau_initial_s, tau_final_s))

    def at(self, t_s):
        """tau(t) in s (array-like t)."""
        return np.interp(t_s, self.times_s, self.delays_s)

    @property
    def is_constant(self) -> bool:
        return len(set(self.delays_s)) == 1


def parse_delay_schedule(text: str) -> DelaySchedule:
    """Parse ``"t0:tau0,t1:tau1,..."`` (seconds) into a :class:`DelaySchedule`."""
    times, delays = [], []
    for item in text.split(","):
        parts = item.strip().split(":")
        if len(parts) != 2:
            raise InputError(
                f"expected time:delay pairs separated by commas, got {item.strip()!r}", parameter="delay_schedule"
            )
        try:
            times.append(float(parts[0]))
            delays.append(float(parts[1]))
        except ValueError:
            raise InputError(f"not a number in {item.strip()!r}", parameter="delay_schedule") from None
    return DelaySchedule(tuple(times), tuple(delays))


#: The most stored values (steps x stored arrays x runs) a run or an ensemble may hold: 4e7 doubles, 320 MB,
#: so that a run and its written copy stay well under a gigabyte. A single run stores four arrays (t, x, v, a):
#: 1e7 steps, 100 s at the paper's step.
MAX_STORED_VALUES = 40_000_000


def check_run_size(dt_s: float, duration_s: float, arrays: int = 4) -> int:
    """The number of steps of a run, refused past :data:`MAX_STORED_VALUES` stored values (``arrays`` per step)."""
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise InputError(f"dt_s must be a finite number > 0, got {dt_s!r}", parameter="dt_s")
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"duration_s must be a finite number > 0, got {duration_s!r}", parameter="duration_s")
    steps = duration_s / dt_s
    if not steps * arrays <= MAX_STORED_VALUES:
        raise InputError(
            f"duration_s / dt_s = {steps:.3g} steps would store {steps * arrays * 8 / 1e9:.3g} GB; at most "
            f"{MAX_STORED_VALUES // arrays:g} steps ({MAX_STORED_VALUES * 8 / 1e9:.2g} GB): use a larger dt_s "
            f"or a run of at most {MAX_STORED_VALUES / arrays * dt_s:.3g} s",
            parameter="duration_s",
        )
    steps = int(round(steps))
    if steps < 1:
        raise InputError(
            f"duration_s ({duration_s!r}) must be at least one step dt_s ({dt_s!r})", parameter="duration_s"
        )
    return steps


def check_output_spacing(output_dt_s: float, duration_s: float) -> int:
    """The number of output values at t = 0, output_dt_s, ... up to ``duration_s`` (the run's steps' span),
    refused past :data:`MAX_STORED_VALUES` (four arrays) or for a spacing that is not a finite number > 0."""
    if not (math.isfinite(output_dt_s) and output_dt_s > 0):  # as check_run_size takes dt_s
        raise InputError(f"output_dt_s must be a finite number > 0, got {output_dt_s!r}", parameter="output_dt_s")
    if output_dt_s > duration_s * (1 + 1e-12):
        raise InputError(
            f"output_dt_s ({output_dt_s!r}) must be at most the run's length ({duration_s:.6g} s)",
            parameter="output_dt_s",
        )
    count = duration_s / output_dt_s
    if not count * 4 <= MAX_STORED_VALUES:
        raise InputError(
            f"duration_s / output_dt_s = {count:.3g} output values; at most {MAX_STORED_VALUES // 4:g}: use a larger "
            "output_dt_s",
            parameter="output_dt_s",
        )
    return int(math.floor(count + 1e-9)) + 1


#: The largest |s| dt a run may take, |s| the fastest rate it must follow (:func:`largest_step_s`). Classical RK4
#: is unstable past |s| dt of about 2.8 (on the imaginary axis); 1.5 keeps four steps per period of the fastest
#: oscillation and a margin of 1.9 from instability, and admits the coarsest step the paper used, 1e-4 s for its
#: mode (Sec. 4.1: |s| dt = 1.1).
MAX_RATE_STEP = 1.5


#: The same limit for the sixth-order scheme. Butcher's method amplifies an undamped oscillation slightly:
#: |R(i y)| - 1 = 6e-12 at y = |s| dt = 0.1, 2.4e-6 at 0.5, 5.4e-4 at 1 (its stability polynomial is the
#: exponential's Taylor polynomial of degree 6 less z^7 / 2160). At 0.5 any damping ratio above 5e-6 outweighs it.
MAX_RATE_STEP_RK6 = 0.5


def largest_step_s(modes: ModeArrays, scheme: str = "rk4") -> np.ndarray:
    """The largest step dt_s (s) that resolves each mode: ``MAX_RATE_STEP / |s|_max`` (``MAX_RATE_STEP_RK6`` for
    the sixth-order scheme) with
    ``|s|_max = sqrt(omega_n^2 + |k_n|) + 2 n``, which bounds the frequency of any root with Re s >= 0
    (|s^2 + 2 n s + omega_n^2| = |k_n| there) and the rates of the delay-free part (omega_n, or up to 2 n
    when overdamped), the eigenvalues an explicit step must keep stable."""
    rate = np.sqrt(modes.omega_n_sq + np.abs(modes.coupling_per_s2)) + 2.0 * modes.damping_rate_1_s
    return (MAX_RATE_STEP_RK6 if scheme == "rk6" else MAX_RATE_STEP) / rate


def check_resolved(modes: ModeArrays, dt_s: float, scheme: str = "rk4") -> None:
    """Refuse a step that cannot resolve every one of ``modes`` (see :func:`largest_step_s`): a larger one
    would make the integrator itself blow up, and the blow-up would look like squeal."""
    largest = largest_step_s(modes.atleast_1d(), scheme)
    worst = int(np.argmin(largest))
    if dt_s > largest[worst]:
        f = float(modes.atleast_1d().natural_frequency_hz[worst])
        raise InputError(
            f"the time step dt_s = {dt_s:g} s cannot resolve the mode (f_n = {f:g} Hz, k_n = "
            f"{float(modes.atleast_1d().coupling_per_s2[worst]):g} 1/s^2): it needs dt_s <= {largest[worst]:.3g} s "
            + (
                "(the sixth-order scheme amplifies oscillations past that, which would look like squeal)"
                if scheme == "rk6"
                else "(RK4 itself grows without bound past about 2.8 times that, which would look like squeal)"
            ),
            parameter="dt_s",
        )


def check_pulse(excitation: Excitation, dt_s: float, duration_s: float) -> None:
    """Refuse a pulse the run would not see whole: one that starts after the run or does not end within it, or a
    rectangular one under half a step wide (its edges fall on the step grid, so it would vanish)."""
    if excitation.start_s >= duration_s:
        raise InputError(
            f"the pulse starts at {excitation.start_s:g} s, after the run ({duration_s:g} s)", parameter="start_s"
        )
    if excitation.shape == "rect" and excitation.width_s < 0.5 * dt_s:
        raise InputError(
            f"the pulse is {excitation.width_s:g} s wide, under half a step ({dt_s:g} s): it would vanish",
            parameter="width_s",
        )
    if not excitation.start_s + excitation.width_s < duration_s:
        raise InputError(
            f"the pulse from {excitation.start_s:g} s lasting {excitation.width_s:g} s does not end within the run "
            f"({duration_s:g} s): at most {duration_s - excitation.start_s:.6g} s wide",
            parameter="width_s",
        )


def check_delay(schedule: DelaySchedule, dt_s: float) -> None:
    shortest = min(schedule.delays_s)
    if shortest < dt_s * (1.0 - 1e-12):
        raise InputError(
            f"the delay ({shortest!r} s) must be at least the time step dt_s ({dt_s!r} s): a shorter delay would "
            "need the state inside the step being computed; reduce dt_s",
            parameter="delay_s",
        )
