"""An orbit in physical units: the scaling from the normalised problem (P) back to metres and seconds, the
orbit's summary (amplitudes, frequency, open fraction, multipliers) and waveform, and the solver's domain
(|k_n| < omega_n^2, at most :data:`MAX_DELAY_PERIODS` periods of delay).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.orbits.collocation import _breaks, _kernel_basis, _kernel_sample, _State, kernels
from squeal_delay.orbits.floquet import _multipliers

#: ``status`` of :func:`periodic_orbit`.
ORBIT_STATUS = ("orbit", "no_orbit_equilibrium_stable", "unbounded")


#: Columns of :func:`branch_rows` (the ``orbit-branch`` command's CSV).
BRANCH_COLUMNS = (
    "delay_s",
    "period_s",
    "freq_hz",
    "x_max_m",
    "x_min_m",
    "open_fraction",
    "floquet_max_abs",
    "stable",
    "df_x_max_m",
)


@dataclass(frozen=True)
class OrbitPoint:
    """One periodic orbit of the contact-separation model, in SI units.

    Attributes
    ----------
    delay_s, coupling_per_s2:
        The delay tau (s) and coupling k_n (1/s^2) it belongs to.
    period_s, freq_hz:
        Period T (s) and frequency 1 / T (Hz).
    x_max_m, x_min_m:
        Largest and smallest displacement over the period (m); infinite at the band's edge (eps = 0).
    open_fraction:
        Fraction of the period during which the contact is open (friction gone: k_n x(t - tau) < -mu N0 / m).
    multipliers:
        Floquet multipliers, largest modulus first (the trivial one included).
    floquet_max_abs:
        Largest modulus of a multiplier other than the trivial one; the orbit is stable when it is < 1.
    trivial_multiplier_error:
        |mu_trivial - 1|: the discretization's accuracy check (0 in exact arithmetic).
    eps:
        1 / A, the floor over the amplitude in the scaled problem (P): 1 at the birth, 0 at the band's edge.
    """

    delay_s: float
    coupling_per_s2: float
    period_s: float
    freq_hz: float
    x_max_m: float
    x_min_m: float
    open_fraction: float
    multipliers: tuple
    floquet_max_abs: float
    trivial_multiplier_error: float
    eps: float

    @property
    def stable(self) -> bool:
        return bool(self.floquet_max_abs < 1.0)


@dataclass(frozen=True)
class _Scale:
    """Conversion between the scaled problem (P) and SI units for one mode and contact."""

    omega_n: float
    zeta: float
    coupling_per_s2: float
    floor_m_s2: float  # mu N0 / m > 0

    @classmethod
    def of(cls, mode, contact) -> _Scale:
        return cls(mode.natural_frequency_rad_s, mode.damping_ratio, mode.coupling_per_s2, -contact.friction_floor_m_s2)

    def with_coupling(self, coupling_per_s2: float) -> _Scale:
        return replace(self, coupling_per_s2=coupling_per_s2)

    @property
    def k(self) -> float:
        return self.coupling_per_s2 / self.omega_n**2

    def x_per_y(self, coupling_per_s2: float) -> float:
        """x = sign(k_n) c y with c = mu N0 / (m |k_n|) (m per unit of y)."""
        return math.copysign(self.floor_m_s2 / abs(coupling_per_s2), coupling_per_s2)


def _extremes(s: _State) -> tuple[float, float]:
    """Largest and smallest w over the period: the samples' extremes (8 a node interval) refined by regula falsi
    on w_u = 0 inside the sample spacing around them (compiled:
    :func:`~squeal_delay.orbits.collocation_kernels.extremes`)."""
    m = s.mesh.degree
    w = np.ascontiguousarray(s.w, dtype=float)
    return kernels.extremes(_breaks(s.mesh), m, _kernel_basis(m), _kernel_sample(m, 8 * m), w)


def _open_fraction(s: _State) -> float:
    """The share of the period the contact is open (w < -eps; compiled:
    :func:`~squeal_delay.orbits.collocation_kernels.open_fraction`)."""
    m = s.mesh.degree
    w = np.ascontiguousarray(s.w, dtype=float)
    return kernels.open_fraction(_breaks(s.mesh), m, _kernel_basis(m), _kernel_sample(m, 6 * m), w, float(s.eps))


def _summary(s: _State, scale: _Scale) -> OrbitPoint:
    mu, i = _multipliers(s, scale.zeta)
    others = np.delete(mu, i)
    kn = s.coupling * scale.omega_n**2
    hi, lo = _extremes(s)
    if s.eps > 0:
        a = scale.x_per_y(kn) / s.eps
        x_max, x_min = (a * hi, a * lo) if a > 0 else (a * lo, a * hi)
    else:
        x_max, x_min = math.inf, -math.inf
    period = s.period / scale.omega_n
    return OrbitPoint(
        delay_s=s.delay / scale.omega_n,
        coupling_per_s2=kn,
        period_s=period,
        freq_hz=1.0 / period,
        x_max_m=float(x_max),
        x_min_m=float(x_min),
        open_fraction=_open_fraction(s),
        multipliers=tuple(complex(z) for z in mu),
        floquet_max_abs=float(np.max(np.abs(others))) if len(others) else 0.0,
        trivial_multiplier_error=float(abs(mu[i] - 1.0)),
        eps=float(s.eps),
    )


def _waveform(s: _State, scale: _Scale, points: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """(t_s, x_m) over one period of the orbit, t = 0 at the largest displacement of w."""
    u = np.linspace(0.0, 1.0, points, endpoint=False)
    value, _ = s.mesh.evaluation(u)
    kn = s.coupling * scale.omega_n**2
    return u * s.period / scale.omega_n, (scale.x_per_y(kn) / s.eps) * (value @ s.w)


#: The longest delay taken, in periods of the mode's natural frequency: the monodromy operator's history grows
#: with tau / T (about 100 coordinates a period), and the crossings with it.
MAX_DELAY_PERIODS = 12.0


def check_orbit_coupling(mode) -> None:
    """Refuse |k_n| >= omega_n^2. For k_n >= omega_n^2 a real root s > 0 exists at every delay (the model diverges
    statically, not in squeal); for k_n <= -omega_n^2 the describing function's orbits have frequencies near
    sqrt(|k_n|) rad/s, far above the mode's, whose delay spans more periods than the solver takes."""
    wn2 = mode.natural_frequency_rad_s**2
    if abs(mode.coupling_per_s2) >= wn2:
        raise InputError(
            f"|k_n| = {abs(mode.coupling_per_s2):g} 1/s^2 is not below omega_n^2 = {wn2:.6g} 1/s^2: "
            + (
                "a real root s > 0 at every delay (static divergence, not a squeal cycle)"
                if mode.coupling_per_s2 > 0
                else "its orbits would oscillate far above the mode's frequency"
            )
            + "; the orbit solver takes |k_n| < omega_n^2",
            parameter="coupling_per_s2",
        )


def check_delay_periods(delay_s: float, natural_frequency_hz: float, parameter: str = "delay_s") -> None:
    """Refuse a delay of more than :data:`MAX_DELAY_PERIODS` natural periods, saying the largest allowed;
    ``parameter`` names the delay given (the error blames it)."""
    periods = delay_s * natural_frequency_hz
    if periods > MAX_DELAY_PERIODS:
        raise InputError(
            f"a delay of {delay_s:g} s spans {periods:.3g} periods of the {natural_frequency_hz:g} Hz mode; the orbit "
            f"solver takes at most {MAX_DELAY_PERIODS:g} (delay <= {MAX_DELAY_PERIODS / natural_frequency_hz:.4g} s)",
            parameter=parameter,
        )
