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

from squeal_delay.errors import InputError

__all__ = [
    "MIN_NATURAL_FREQUENCY_HZ",
    "PAPER_MODE",
    "ModeParameters",
    "ModeArrays",
    "characteristic_function",
    "characteristic_derivative",
    "root_velocity",
    "delay_free_coefficients",
]


#: The lowest natural frequency taken, Hz. The direct method's quadratic in omega^2 (Eq. (3)) holds omega_n^4: it
#: underflows to zero below 2e-78 Hz, and near it loses its digits (at 1e-100 Hz a stable mode was called a
#: double root). At 1e-3 Hz omega_n^4 = 1.6e-9, far inside the normal range, as is every other term for any
#: damping ratio and coupling the ranges allow; no structural mode lies below it.
MIN_NATURAL_FREQUENCY_HZ = 1e-3


def _require_finite(name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a real number, got {value!r}", parameter=name) from None
    if not math.isfinite(value):
        raise InputError(f"{name} must be finite, got {value!r}", parameter=name)
    return value


@dataclass(frozen=True)
class ModeParameters:
    """One vibration mode of the friction system, in the paper's terms (Sec. 3.1).

    Attributes
    ----------
    natural_frequency_hz:
        Natural frequency f_n of the mode, Hz (>= :data:`MIN_NATURAL_FREQUENCY_HZ`). ``omega_n = 2 pi f_n``.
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
        if not f >= MIN_NATURAL_FREQUENCY_HZ:
            raise InputError(
                f"natural_frequency_hz must be >= {MIN_NATURAL_FREQUENCY_HZ:g} Hz (below it omega_n^4 nears underflow "
                f"and the stability analysis loses its digits), got {f!r}",
                parameter="natural_frequency_hz",
            )
        if z < 0.0:
            raise InputError(f"damping_ratio must be >= 0, got {z!r}", parameter="damping_ratio")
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


@dataclass(frozen=True, eq=False)
class ModeArrays:
    """Many modes of Eq. (1) at once: the rates that appear in it, as float arrays of one shape.

    The one vectorized representation of modes used by the closed forms (:mod:`squeal_delay.stability.direct`), the
    propensity maps and the summary simulations, so that no caller converts back and forth.

    Attributes
    ----------
    omega_n_sq:
        omega_n^2, rad^2/s^2.
    damping_rate_1_s:
        n = zeta omega_n, 1/s.
    coupling_per_s2:
        k_n, 1/s^2.
    """

    omega_n_sq: np.ndarray
    damping_rate_1_s: np.ndarray
    coupling_per_s2: np.ndarray

    def __post_init__(self) -> None:
        arrays = np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (self.omega_n_sq, self.damping_rate_1_s, self.coupling_per_s2))
        )
        for name, value in zip(("omega_n_sq", "damping_rate_1_s", "coupling_per_s2"), arrays):
            object.__setattr__(self, name, np.array(value))  # a copy of its own, not a broadcast view

    @classmethod
    def from_parameters(cls, natural_frequency_hz, damping_ratio, coupling_per_s2) -> ModeArrays:
        """From the parameters of :class:`ModeParameters` (arrays or scalars, broadcast)."""
        wn = 2.0 * np.pi * np.asarray(natural_frequency_hz, dtype=float)
        return cls(wn * wn, np.asarray(damping_ratio, dtype=float) * wn, coupling_per_s2)

    @classmethod
    def of(cls, *modes: ModeParameters) -> ModeArrays:
        """The given modes, one element each."""
        return cls.from_parameters(
            [m.natural_frequency_hz for m in modes],
            [m.damping_ratio for m in modes],
            [m.coupling_per_s2 for m in modes],
        )

    @property
    def shape(self) -> tuple[int, ...]:
        return self.omega_n_sq.shape

    def __len__(self) -> int:
        return len(self.omega_n_sq)

    def __getitem__(self, index) -> ModeArrays:
        return ModeArrays(self.omega_n_sq[index], self.damping_rate_1_s[index], self.coupling_per_s2[index])

    def with_coupling(self, coupling_per_s2) -> ModeArrays:
        """The same modes with another k_n (broadcast)."""
        return ModeArrays(self.omega_n_sq, self.damping_rate_1_s, coupling_per_s2)

    def atleast_1d(self) -> ModeArrays:
        return self if self.omega_n_sq.ndim else self[None]

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """f_n = omega_n / (2 pi), Hz."""
        return np.sqrt(self.omega_n_sq) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """zeta = n / omega_n."""
        return self.damping_rate_1_s / np.sqrt(self.omega_n_sq)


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
