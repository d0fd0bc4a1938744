"""The squealing vibration model with time delay, paper Sec. 2.1 and 3.1.

Eq. (1) of the paper, per unit modal mass::

    x''(t) + 2 n x'(t) + omega_n**2 x(t) = k_n x(t - tau)

with ``n`` the damping rate (1/s), ``omega_n`` the natural circular frequency (rad/s),
``k_n`` the integrated contact-and-friction coefficient (1/s**2; the paper writes N/m, but in
Eq. (1) per unit mass it is a rate squared) and ``tau`` the delay between the varying normal
force and the friction it causes (s).

Its characteristic function, Eq. (2), is ``F(s, tau) = s**2 + 2 n s + omega_n**2 - k_n exp(-tau s)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "PAPER_MODE",
    "ModeParameters",
    "characteristic_function",
    "characteristic_derivative",
    "root_velocity",
    "delay_free_coefficients",
]


def _require_finite(name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


@dataclass(frozen=True)
class ModeParameters:
    """One vibration mode of the friction system, in the paper's terms (Sec. 3.1).

    Attributes
    ----------
    natural_frequency_hz:
        Natural frequency f_n of the mode, Hz (> 0). ``omega_n = 2 pi f_n``.
    damping_ratio:
        Damping ratio zeta (>= 0). The paper's damping rate is ``n = zeta * omega_n``
        (its example: n = 0.005 omega_n).
    coupling_per_s2:
        Integrated coefficient k_n of contact and friction, 1/s**2 (any finite real;
        the paper's example is 3e7).
    """

    natural_frequency_hz: float
    damping_ratio: float
    coupling_per_s2: float

    def __post_init__(self) -> None:
        f = _require_finite("natural_frequency_hz", self.natural_frequency_hz)
        z = _require_finite("damping_ratio", self.damping_ratio)
        k = _require_finite("coupling_per_s2", self.coupling_per_s2)
        if f <= 0.0:
            raise ValueError(f"natural_frequency_hz must be > 0, got {f!r}")
        if z < 0.0:
            raise ValueError(f"damping_ratio must be >= 0, got {z!r}")
        object.__setattr__(self, "natural_frequency_hz", f)
        object.__setattr__(self, "damping_ratio", z)
        object.__setattr__(self, "coupling_per_s2", k)

    @property
    def natural_frequency_rad_s(self) -> float:
        """omega_n = 2 pi f_n, rad/s."""
        return 2.0 * math.pi * self.natural_frequency_hz

    @property
    def damping_rate_1_s(self) -> float:
        """The paper's damping rate n = zeta omega_n, 1/s (Eq. (1))."""
        return self.damping_ratio * self.natural_frequency_rad_s


#: The paper's example mode (Sec. 3.1): omega_n = 2 pi 1500 rad/s, n = 0.005 omega_n, k_n = 3e7.
PAPER_MODE = ModeParameters(natural_frequency_hz=1500.0, damping_ratio=0.005, coupling_per_s2=3.0e7)


def characteristic_function(s, delay_s: float, mode: ModeParameters):
    """F(s, tau) = s^2 + 2 n s + omega_n^2 - k_n exp(-tau s), Eq. (2). ``s`` in 1/s (array-like)."""
    s = np.asarray(s, dtype=complex)
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    return s * s + 2.0 * n * s + wn2 - mode.coupling_per_s2 * np.exp(-delay_s * s)


def characteristic_derivative(s, delay_s: float, mode: ModeParameters):
    """dF/ds = 2 s + 2 n + k_n tau exp(-tau s), the denominator of Eq. (4)."""
    s = np.asarray(s, dtype=complex)
    n = mode.damping_rate_1_s
    return 2.0 * s + 2.0 * n + mode.coupling_per_s2 * delay_s * np.exp(-delay_s * s)


def root_velocity(s, delay_s: float, mode: ModeParameters):
    """ds/dtau along a characteristic root, Eq. (4): -s k_n e^{-tau s} / (2 s + 2 n + k_n tau e^{-tau s}). 1/s^2."""
    s = np.asarray(s, dtype=complex)
    return -s * mode.coupling_per_s2 * np.exp(-delay_s * s) / characteristic_derivative(s, delay_s, mode)


def delay_free_coefficients(mode: ModeParameters) -> tuple[float, float, float]:
    """Coefficients (1, 2n, omega_n^2 - k_n) of the characteristic polynomial at tau = 0."""
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    return (1.0, 2.0 * n, wn2 - mode.coupling_per_s2)
