"""Time-domain simulation of a model of n degrees of freedom (beyond the paper): friction that couples modes and
acts a delay late, linear or with contact separation at each contact.

``M x'' + C x' + K x = D x(t - tau) + e_k p(t)``

(:class:`squeal_delay.model.coupled.CoupledModel`; the paper's Eq. (1) is n = 1), from the constant history
x(t) = x0, x'(t) = 0 for t <= 0, with a force pulse p(t) on one degree of freedom k. The schemes are the one-mode
engine's (:mod:`squeal_delay.simulation.simulate`): classical RK4 with cubic Hermite history (order 4) or with
linear history (Simulink's ode4 and Transport Delay, order 2), and Butcher's sixth-order method with quintic
Hermite history (order 6), at a fixed step, with a constant delay or a :class:`DelaySchedule`.

**Contact separation** (:class:`Contact`), the paper's one-sided law (Sec. 4.2.1) at each contact. A contact
has a normal direction n and a tangential direction t over the degrees of freedom, a contact stiffness kappa and a
preload N0: its normal force is ``N = N0 + kappa u``, u = n . x the normal displacement (compression positive),
cut at 0 when the contact opens (u < -N0 / kappa). Its friction force ``mu N(t - tau)`` (the part beta that acts
late; ``mu N(t)`` the rest) acts along t. The model's matrices are the closed contact's linearization: D holds
``beta mu kappa t n^T``, K holds ``-(1 - beta) mu kappa t n^T`` and, where the contact's spring is part of the model
(``spring_in_stiffness``), ``kappa n n^T``. While a contact is open the run replaces u by -N0 / kappa in each of
these terms, so that its normal force and its friction vanish. For n = 1 with the spring outside the modal model
this is today's one-mode law, ``max(k_n x(t - tau), -mu N0 / m)``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.contacts import Contact
from squeal_delay.model.coupled import CoupledModel
from squeal_delay.simulation.coupled_unrolled import MAX_UNROLLED_CONTACTS, MAX_UNROLLED_DOF, unrolled_kernel
from squeal_delay.simulation.inputs import (
    MAX_RATE_STEP,
    MAX_RATE_STEP_RK6,
    PULSE_SHAPES,
    DelaySchedule,
    check_delay,
    check_run_size,
)
from squeal_delay.simulation.simulate import watch_run

__all__ = [
    "COUPLED_SCHEMES",
    "Contact",
    "CoupledSimulationResult",
    "ForcePulse",
    "TABLEAUX",
    "check_run_step",
    "contact_rows",
    "coupled_simulate",
    "largest_coupled_step_s",
]

#: Integration schemes and the history interpolants each takes (the first is its default), as one mode's.
COUPLED_SCHEMES = {"rk4": ("hermite", "linear"), "rk6": ("quintic",)}

_RK4 = (
    [[0.0] * 4, [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    [1 / 6, 1 / 3, 1 / 3, 1 / 6],
    [0.0, 0.5, 0.5, 1.0],
)
# Butcher's seven-stage method of order six (Butcher 1964; Hairer, Norsett & Wanner, Solving ODEs I, Sec. II.5)
_RK6 = (
    [
        [0.0] * 7,
        [1 / 3, 0, 0, 0, 0, 0, 0],
        [0, 2 / 3, 0, 0, 0, 0, 0],
        [1 / 12, 1 / 3, -1 / 12, 0, 0, 0, 0],
        [-1 / 16, 9 / 8, -3 / 16, -3 / 8, 0, 0, 0],
        [0, 9 / 8, -3 / 8, -3 / 4, 1 / 2, 0, 0],
        [9 / 44, -9 / 11, 63 / 44, 18 / 11, 0, -16 / 11, 0],
    ],
    [11 / 120, 0, 27 / 40, 27 / 40, -4 / 15, -4 / 15, 11 / 120],
    [0, 1 / 3, 2 / 3, 1 / 3, 1 / 2, 1 / 2, 1],
)

#: The Butcher tableaux (a, b, c) of the schemes.
TABLEAUX = {"rk4": tuple(np.array(p, dtype=float) for p in _RK4), "rk6": tuple(np.array(p, dtype=float) for p in _RK6)}


@dataclass(frozen=True)
class ForcePulse:
    """A force pulse p(t) (N) on the degree of freedom ``dof`` (its index from 0): ``amplitude_N`` from ``start_s``
    for ``width_s`` seconds, ``shape`` ``rect`` (two steps, the paper's Sec. 4.1) or ``smooth`` (a bump), as
    :class:`squeal_delay.simulation.inputs.Excitation`."""

    dof: int
    amplitude_N: float
    start_s: float
    width_s: float
    shape: str = "rect"

    def __post_init__(self) -> None:
        for name in ("amplitude_N", "start_s", "width_s"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"{name} must be finite, got {getattr(self, name)!r}", parameter=name)
        if self.start_s < 0 or not self.width_s > 0:
            raise InputError(
                f"the pulse needs start_s >= 0 and width_s > 0, got {self.start_s!r}, {self.width_s!r}",
                parameter="start_s" if self.start_s < 0 else "width_s",
            )
        if self.shape not in PULSE_SHAPES:
            raise InputError(f"shape must be one of {', '.join(PULSE_SHAPES)}, got {self.shape!r}", parameter="shape")


@dataclass(frozen=True)
class CoupledSimulationResult:
    """Dense output at every step: t (steps + 1), x, v and a (steps + 1, n), and each contact's normal force
    (steps + 1, contacts; None without contact separation)."""

    t_s: np.ndarray
    x_m: np.ndarray
    v_m_s: np.ndarray
    a_m_s2: np.ndarray
    normal_force_N: np.ndarray | None = None
    dof_names: tuple[str, ...] = ()
    settings: dict = field(default_factory=dict)

    def columns(self, contact_names=()) -> dict[str, np.ndarray]:
        """The output columns by name: ``t_s``, then ``x_<dof>_m`` and ``v_<dof>_m_s`` for every degree of freedom,
        then ``normal_force_<contact>_N`` for every contact (``normal_force_N`` for a single unnamed one)."""
        out = {"t_s": self.t_s}
        for k, name in enumerate(self.dof_names):
            out[f"x_{name}_m"] = self.x_m[:, k]
        for k, name in enumerate(self.dof_names):
            out[f"v_{name}_m_s"] = self.v_m_s[:, k]
        if self.normal_force_N is not None:
            count = self.normal_force_N.shape[1]
            names = list(contact_names) or ([""] if count == 1 else [f"c{k + 1}" for k in range(count)])
            for k, name in enumerate(names):
                out[f"normal_force_{name}_N" if name else "normal_force_N"] = self.normal_force_N[:, k]
        return out


def largest_coupled_step_s(model: CoupledModel, scheme: str = "rk4") -> float:
    """The largest step (s) that resolves ``model``: the one-mode rule (:func:`squeal_delay.simulation.inputs.
    largest_step_s`) with |s|_max the bound on every root with Re s >= 0 and on the delay-free rates,
    :meth:`CoupledModel.root_radius_rad_s`."""
    rate = model.root_radius_rad_s(0.0, 0.0)
    limit = MAX_RATE_STEP_RK6 if scheme == "rk6" else MAX_RATE_STEP
    return limit / rate if rate > 0 else math.inf


def check_run_step(model: CoupledModel, delay, dt_s: float, scheme: str = "rk4") -> None:
    """Refuse a step ``dt_s`` (s) longer than the delay (a constant one, s, or a :class:`DelaySchedule`) or than
    :func:`largest_coupled_step_s`: a longer one would need the state inside the step, or make the scheme itself
    grow, which would look like squeal."""
    schedule = delay if isinstance(delay, DelaySchedule) else DelaySchedule.constant(delay)
    check_delay(schedule, dt_s)
    largest = largest_coupled_step_s(model, scheme)
    if dt_s > largest:
        raise InputError(
            f"the time step dt_s = {dt_s:g} s cannot resolve the model (its roots reach |s| = "
            f"{model.root_radius_rad_s():.4g} rad/s): it needs dt_s <= {largest:.3g} s",
            parameter="dt_s",
        )


def contact_rows(model: CoupledModel, contacts) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """What the kernels need of ``contacts`` (module doc): per contact its normal direction (``normal``), the
    directions of its delayed friction, its instant friction and its normal spring, each times its gain per unit
    mass (``delayed``, ``instant``, ``spring``; (contacts, n) each), and the normal displacement at which it opens,
    -N0 / kappa (m)."""
    n = model.dof
    inv = np.linalg.inv(model.mass_kg)
    contacts = tuple(contacts)
    rows = {k: np.zeros((len(contacts), n)) for k in ("normal", "delayed", "instant", "spring")}
    u_floor = np.zeros(len(contacts))
    for c, contact in enumerate(contacts):
        if len(contact.normal) != n or len(contact.tangential) != n:
            raise InputError(
                f"contact {contact.name or c + 1}: its directions need {n} entries (one per degree of freedom)",
                parameter="contacts",
            )
        normal, tangent = np.asarray(contact.normal), np.asarray(contact.tangential)
        kappa, mu, beta = contact.stiffness_N_per_m, contact.friction_coefficient, contact.delayed_fraction
        rows["normal"][c] = normal
        rows["delayed"][c] = inv @ (beta * mu * kappa * tangent)
        rows["instant"][c] = inv @ ((1.0 - beta) * mu * kappa * tangent)
        rows["spring"][c] = inv @ (kappa * normal) if contact.spring_in_stiffness else 0.0
        u_floor[c] = -contact.preload_N / kappa
    return rows, u_floor


def coupled_simulate(
    model: CoupledModel,
    delay: float | DelaySchedule,
    duration_s: float,
    dt_s: float,
    excitation: ForcePulse | None = None,
    scheme: str = "rk4",
    history: str | None = None,
    contacts=(),
    initial_displacement_m=None,
    progress=None,
    kernel: str = "generated",
) -> CoupledSimulationResult:
    """Integrate ``model`` (module doc) for ``duration_s`` seconds at the step ``dt_s``.

    Parameters
    ----------
    model : CoupledModel
        M, C, K, D (SI units): the closed contacts' linearization.
    delay : float or DelaySchedule
        tau (s), at least ``dt_s`` throughout.
    duration_s, dt_s : float
        The run's length and step (s); the step must resolve the model (:func:`largest_coupled_step_s`).
    excitation : ForcePulse, optional
        A force pulse on one degree of freedom (None: none, the run starts from ``initial_displacement_m``).
    scheme, history : str
        ``rk4`` with ``hermite`` (default) or ``linear``, or ``rk6`` with ``quintic``.
    contacts : sequence of Contact
        Contact separation at each (empty: the linear model).
    initial_displacement_m : array_like (n,), optional
        x0 of the constant history x(t) = x0, x'(t) = 0 for t <= 0 (default 0), m.
    progress : callable, optional
        Called about five times a second with a :class:`squeal_delay.progress.Step`.
    kernel : str
        ``generated`` (default): for a constant delay and a model of up to six degrees of freedom and four contacts,
        the kernel written out for its size (:mod:`squeal_delay.simulation.coupled_unrolled`), else the loop
        kernel; ``loops``: the loop kernel (:mod:`squeal_delay.simulation.coupled_engine`), its reference. They
        agree bit for bit.
    """
    n = model.dof
    if scheme not in COUPLED_SCHEMES:
        raise InputError(f"scheme must be one of {', '.join(COUPLED_SCHEMES)}, got {scheme!r}", parameter="scheme")
    history = history or COUPLED_SCHEMES[scheme][0]
    if history not in COUPLED_SCHEMES[scheme]:
        raise InputError(
            f"history must be {' or '.join(COUPLED_SCHEMES[scheme])} with scheme {scheme}, got {history!r}",
            parameter="history",
        )
    steps = check_run_size(dt_s, duration_s, arrays=4 * n)
    schedule = delay if isinstance(delay, DelaySchedule) else DelaySchedule.constant(delay)
    check_run_step(model, schedule, dt_s, scheme)
    x0 = np.zeros(n) if initial_displacement_m is None else np.asarray(initial_displacement_m, dtype=float)
    if x0.shape != (n,) or not np.all(np.isfinite(x0)):
        raise InputError(
            f"initial_displacement_m: must be {n} finite numbers (one per degree of freedom), got {x0.tolist()!r}",
            parameter="initial_displacement_m",
        )
    inv = np.linalg.inv(model.mass_kg)
    cm, km, dm = model._per_mass
    bvec = np.zeros(n)
    pulse = (0.0, 0.0, 1.0, 0)
    if excitation is not None:
        if not 0 <= excitation.dof < n:
            raise InputError(
                f"the pulse's degree of freedom must be 1 .. {n}, got {excitation.dof + 1}", parameter="dof"
            )
        if excitation.start_s >= duration_s or not excitation.start_s + excitation.width_s < duration_s:
            raise InputError(
                f"the pulse from {excitation.start_s:g} s lasting {excitation.width_s:g} s must end within the run "
                f"({duration_s:g} s)",
                parameter="width_s",
            )
        if excitation.shape == "rect" and excitation.width_s < 0.5 * dt_s:
            raise InputError(f"the pulse is under half a step ({dt_s:g} s) wide: it would vanish", parameter="width_s")
        bvec = inv[:, excitation.dof].copy()
        pulse = (excitation.amplitude_N, excitation.start_s, excitation.width_s, PULSE_SHAPES[excitation.shape])
    rows, u_floor = contact_rows(model, contacts)
    from squeal_delay.simulation.coupled_engine import KINDS, kernel_for

    if kernel not in ("generated", "loops"):
        raise InputError(f"kernel must be generated or loops, got {kernel!r}", parameter="kernel")
    constant = len(schedule.times_s) == 1
    if kernel == "generated" and constant and n <= MAX_UNROLLED_DOF and len(u_floor) <= MAX_UNROLLED_CONTACTS:
        integrate = unrolled_kernel(n, len(u_floor), len(TABLEAUX[scheme][1]), history == "quintic")
    else:
        integrate = kernel_for(n)

    rk_a, rk_b, rk_c = TABLEAUX[scheme]
    x = np.empty((steps + 1, n)) if progress is None else np.full((steps + 1, n), np.nan)
    v = np.empty((steps + 1, n))
    a = np.empty((steps + 1, n))
    a_end = np.zeros((steps + 1, n))
    run = functools.partial(
        integrate,
        steps,
        float(dt_s),
        rk_a,
        rk_b,
        rk_c,
        KINDS[history],
        np.ascontiguousarray(cm),
        np.ascontiguousarray(km),
        np.ascontiguousarray(dm),
        np.asarray(schedule.times_s, dtype=float),
        np.asarray(schedule.delays_s, dtype=float),
        *pulse,
        bvec,
        rows["normal"],
        rows["delayed"],
        rows["instant"],
        rows["spring"],
        u_floor,
        x0,
        x,
        v,
        a,
        a_end,
    )
    if progress is None:
        run()
    else:
        watch_run(run, x[:, 0], steps, progress)
    contacts = tuple(contacts)
    normal = np.stack([c.normal_force_N(x) for c in contacts], axis=1) if contacts else None
    settings = {"dt_s": dt_s, "history": history, "steps": steps, "scheme": scheme}
    return CoupledSimulationResult(np.arange(steps + 1) * dt_s, x, v, a, normal, model.dof_names, settings)
