"""Exact stability of Eq. (1) over the delay by Olgac and Sipahi's direct method (paper Sec. 2.2, 3.1).

The steps of Sec. 2.2, as implemented here:

1. Characteristic equation (2): ``s^2 + 2 n s + omega_n^2 = k_n exp(-tau s)``.
2. Rekasius substitution (3): ``exp(-tau s) = (1 - T s) / (1 + T s)`` with real ``T``.
3. At ``s = i omega`` the real and imaginary parts of (3) give the real pairs ``(omega, T)``:
   eliminating ``T`` leaves ``omega^4 + (4 n^2 - 2 omega_n^2) omega^2 + omega_n^4 - k_n^2 = 0``,
   so ``omega^2 = omega_n^2 - 2 n^2 +- sqrt(k_n^2 - 4 n^2 (omega_n^2 - n^2))``, and then
   ``T = -2 n / (omega_n^2 - omega^2 + k_n) = (omega_n^2 - omega^2 - k_n) / (2 n omega^2)``.
4. The delays at which ``s = +-i omega`` is a root: ``tau_l = 2/omega [atan(omega T) + l pi]``.
5. Root tendency ``RT = sgn Re(ds/dtau)`` at ``s = i omega, tau = tau_l``, from Eq. (4).
6. Crossings sorted by ``tau``; each changes the number of roots in Re s > 0 by ``2 RT``,
   starting from the count of the delay-free polynomial ``s^2 + 2 n s + omega_n^2 - k_n``.

Regimes beyond the paper's example are handled explicitly (see :class:`StabilityAnalysis`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.model import ModeParameters, root_velocity

__all__ = [
    "REGIMES",
    "CrossingFrequency",
    "Crossing",
    "StabilityAnalysis",
    "crossing_frequencies",
    "delay_sequence",
    "root_tendency",
    "unstable_roots_delay_free",
    "analyse",
    "minimum_destabilizing_delay",
]

_EPS = np.finfo(float).eps

#: Regimes of Eq. (1) as far as crossings of the imaginary axis go.
REGIMES = {
    "two_frequencies": "two crossing frequencies (|k_n| < omega_n^2 and k_n^2 > 4 n^2 (omega_n^2 - n^2))",
    "one_frequency": "one crossing frequency (|k_n| >= omega_n^2)",
    "no_crossing": "no crossing frequency: stability does not depend on the delay",
    "double_root": "double-root boundary k_n^2 = 4 n^2 (omega_n^2 - n^2): roots touch the axis, none crosses",
}


@dataclass(frozen=True)
class CrossingFrequency:
    """A real pair (omega, T) solving the Rekasius-substituted Eq. (3) at s = i omega (Sec. 2.2 step 3).

    Attributes
    ----------
    omega_rad_s:
        Crossing frequency omega > 0, rad/s.
    rekasius_T_s:
        Rekasius parameter T, s. ``+-inf`` where ``exp(-i omega tau) = -1``, which the substitution
        reaches only in the limit (this happens for n = 0 only).
    root_tendency:
        RT = sgn Re(ds/dtau) from Eq. (4) at the first tau_l >= 0; the same for every l.
    """

    omega_rad_s: float
    rekasius_T_s: float
    root_tendency: int

    @property
    def freq_hz(self) -> float:
        """omega / (2 pi), Hz."""
        return self.omega_rad_s / (2.0 * math.pi)

    @property
    def phase_rad(self) -> float:
        """2 atan(omega T) in [-pi, pi]: omega tau_l = phase + 2 l pi (Sec. 2.2 step 4)."""
        return 2.0 * math.atan(self.omega_rad_s * self.rekasius_T_s)


@dataclass(frozen=True)
class Crossing:
    """One delay at which a root pair +-i omega crosses the imaginary axis (a row of Table 1)."""

    delay_s: float
    omega_rad_s: float
    rekasius_T_s: float
    root_tendency: int
    unstable_before: int
    unstable_after: int
    sequence_index: int

    @property
    def freq_hz(self) -> float:
        return self.omega_rad_s / (2.0 * math.pi)


@dataclass(frozen=True)
class StabilityAnalysis:
    """The outcome of the direct method for one mode over 0 <= tau <= tau_max_s.

    Attributes
    ----------
    mode:
        The mode analysed.
    tau_max_s:
        Upper end of the delay range, s.
    regime:
        A key of :data:`REGIMES`.
    unstable_at_zero_delay:
        Roots in Re s > 0 of the delay-free polynomial (0, 1 or 2).
    unstable_after_zero_delay:
        Roots in Re s > 0 for 0 < tau < first crossing. Differs from the above only for n = 0,
        where the delay-free roots lie on the imaginary axis and leave it by their root tendency.
    frequencies:
        The crossing frequencies, ascending.
    crossings:
        Crossings with 0 < tau <= tau_max_s in ascending tau.
    zero_root:
        True when k_n = omega_n^2: s = 0 is a root for every delay, so the model is never
        asymptotically stable; the counts are of roots with Re s > 0 and exclude it.
    notes:
        Plain-language remarks on special cases met in this analysis.
    """

    mode: ModeParameters
    tau_max_s: float
    regime: str
    unstable_at_zero_delay: int
    unstable_after_zero_delay: int
    frequencies: tuple[CrossingFrequency, ...]
    crossings: tuple[Crossing, ...]
    zero_root: bool = False
    notes: tuple[str, ...] = field(default_factory=tuple)

    def unstable_count(self, delay_s):
        """Number of roots with Re s > 0 at each delay (array-like, s); exact away from crossings.

        At a crossing delay itself the count of the interval just before it is returned
        (the crossing pair is then on the axis, not in Re s > 0).
        """
        delay = np.asarray(delay_s, dtype=float)
        if np.any(delay < 0) or np.any(delay > self.tau_max_s):
            raise ValueError(f"delay_s must lie in [0, {self.tau_max_s!r}] s for this analysis")
        taus = np.array([c.delay_s for c in self.crossings])
        steps = np.array([c.unstable_after - c.unstable_before for c in self.crossings], dtype=int)
        levels = np.concatenate([[self.unstable_after_zero_delay], self.unstable_after_zero_delay + np.cumsum(steps)])
        count = levels[np.searchsorted(taus, delay, side="left")]
        count = np.where(delay == 0.0, self.unstable_at_zero_delay, count)
        return count if count.ndim else int(count)

    def stable_intervals(self) -> list[tuple[float, float]]:
        """Delay intervals (start_s, end_s) within [0, tau_max_s] with no root in Re s > 0.

        Empty when :attr:`zero_root` is set, since a root stays at s = 0. The end points are crossing
        delays (open ends) except for 0 and tau_max_s; a lone delay tau = 0 is returned as (0, 0).
        """
        if self.zero_root:
            return []
        bounds = [0.0] + [c.delay_s for c in self.crossings] + [self.tau_max_s]
        levels = [self.unstable_after_zero_delay] + [c.unstable_after for c in self.crossings]
        intervals = []
        if self.unstable_at_zero_delay == 0 and self.unstable_after_zero_delay != 0:
            intervals.append((0.0, 0.0))
        for lo, hi, level in zip(bounds[:-1], bounds[1:], levels):
            if level == 0 and hi > lo:
                if intervals and intervals[-1][1] == lo and intervals[-1][1] > intervals[-1][0]:
                    intervals[-1] = (intervals[-1][0], hi)
                else:
                    intervals.append((lo, hi))
        return intervals

    def describe_intervals(self) -> str:
        """The stable delay intervals in words, e.g. for the CLI's table format."""
        if self.zero_root:
            return (
                "k_n = omega_n^2: s = 0 is a characteristic root for every delay, so no delay gives "
                "asymptotic stability (the counts exclude that root)."
            )
        parts = []
        for lo, hi in self.stable_intervals():
            if lo == hi:
                parts.append(f"tau = {lo:.6g} s only")
                continue
            left = "0 <= tau" if lo == 0.0 else f"{lo:.6g} s < tau"
            right = f"<= {hi:.6g} s (end of range)" if hi == self.tau_max_s else f"< {hi:.6g} s"
            parts.append(f"{left} {right}")
        if not parts:
            return f"No delay in [0, {self.tau_max_s:.6g}] s is stable."
        return "Stable (no root with Re s > 0) for " + "; ".join(parts) + "; unstable elsewhere in the range."


def unstable_roots_delay_free(mode: ModeParameters) -> int:
    """Roots of s^2 + 2 n s + omega_n^2 - k_n with Re s > 0 (the count at tau = 0, Sec. 2.2 step 6).

    With n >= 0 this is 1 when k_n > omega_n^2 (a real pair of opposite signs) and 0 otherwise;
    roots on the axis (n = 0, or s = 0 when k_n = omega_n^2) are not counted.
    """
    c = mode.natural_frequency_rad_s**2 - mode.coupling_per_s2
    return 1 if c < 0.0 else 0


def _is_zero_root(mode: ModeParameters) -> bool:
    wn2 = mode.natural_frequency_rad_s**2
    return abs(mode.coupling_per_s2 - wn2) <= 4.0 * _EPS * wn2


def _squared_frequencies(mode: ModeParameters) -> tuple[str, list[float]]:
    """Positive roots omega^2 of the magnitude condition |omega_n^2 - omega^2 + 2 i n omega| = |k_n|."""
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    kn = mode.coupling_per_s2
    a = wn2 - 2.0 * n * n
    disc = kn * kn - 4.0 * n * n * (wn2 - n * n)
    tol = 16.0 * _EPS * max(kn * kn, 4.0 * n * n * wn2, 4.0 * n**4)
    if disc < -tol:
        return "no_crossing", []
    if abs(disc) <= tol:
        return "double_root", []
    root = math.sqrt(disc)
    w_plus = a + root
    if w_plus <= 0.0:
        return "no_crossing", []
    # Vieta for the smaller root avoids the cancellation in a - root.
    w_minus = (wn2 - kn) * (wn2 + kn) / w_plus
    if _is_zero_root(mode) or abs(kn + wn2) <= 4.0 * _EPS * wn2:
        w_minus = 0.0  # |k_n| = omega_n^2: this root of the magnitude condition is omega = 0, not a crossing
    squares = [w for w in (w_minus, w_plus) if w > 0.0]
    regime = {2: "two_frequencies", 1: "one_frequency", 0: "no_crossing"}[len(squares)]
    return regime, squares


def _rekasius_T(omega: float, mode: ModeParameters) -> float:
    """T from Eq. (3) at s = i omega, by whichever of its two equivalent forms is better conditioned."""
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    kn = mode.coupling_per_s2
    w2 = omega * omega
    p = wn2 - w2 + kn  # imaginary part: T p = -2 n
    q = wn2 - w2 - kn  # real part:      q = 2 n omega^2 T
    if abs(p) >= abs(q):
        return -2.0 * n / p + 0.0  # + 0.0 turns -0.0 into 0.0
    if n == 0.0:
        return math.copysign(math.inf, q)
    return q / (2.0 * n * w2)


def delay_sequence(omega_rad_s: float, rekasius_T_s: float, tau_max_s: float) -> tuple[np.ndarray, int]:
    """tau_l = 2/omega [atan(omega T) + l pi] for the l with 0 <= tau_l <= tau_max_s (Sec. 2.2 step 4).

    Returns the delays (s, ascending) and the index l of the first one.
    """
    phase = 2.0 * math.atan(omega_rad_s * rekasius_T_s)
    first = 0 if phase >= 0.0 else 1
    last = math.floor((tau_max_s * omega_rad_s - phase) / (2.0 * math.pi))
    l = np.arange(first, max(last, first - 1) + 1)
    taus = (phase + 2.0 * math.pi * l) / omega_rad_s
    keep = (taus >= 0.0) & (taus <= tau_max_s)
    return taus[keep], first


def root_tendency(omega_rad_s: float, delay_s: float, mode: ModeParameters) -> int:
    """RT = sgn Re(ds/dtau) at s = i omega, tau = delay_s, from Eq. (4)."""
    value = float(np.real(root_velocity(1j * omega_rad_s, delay_s, mode)))
    return int(np.sign(value))


def crossing_frequencies(mode: ModeParameters) -> tuple[str, tuple[CrossingFrequency, ...]]:
    """The regime (a key of :data:`REGIMES`) and the real pairs (omega, T) of Eq. (3), ascending in omega."""
    regime, squares = _squared_frequencies(mode)
    pairs = []
    for w2 in squares:
        omega = math.sqrt(w2)
        T = _rekasius_T(omega, mode)
        phase = 2.0 * math.atan(omega * T)
        first_tau = (phase if phase >= 0.0 else phase + 2.0 * math.pi) / omega
        pairs.append(CrossingFrequency(omega, T, root_tendency(omega, first_tau, mode)))
    return regime, tuple(pairs)


def analyse(mode: ModeParameters, tau_max_s: float) -> StabilityAnalysis:
    """Run the direct method of Sec. 2.2 on ``mode`` for 0 <= tau <= tau_max_s (s, > 0).

    Returns the crossings in ascending delay with the number of unstable roots on each side,
    i.e. the paper's Table 1 (Sec. 3.1) for any mode.
    """
    tau_max_s = float(tau_max_s)
    if not (math.isfinite(tau_max_s) and tau_max_s > 0.0):
        raise ValueError(f"tau_max_s must be a finite number > 0, got {tau_max_s!r}")
    regime, freqs = crossing_frequencies(mode)
    notes = []
    zero_root = _is_zero_root(mode)
    if zero_root:
        notes.append("k_n = omega_n^2: s = 0 is a root for every delay; it is not counted as unstable.")
    if regime == "double_root":
        notes.append("k_n^2 = 4 n^2 (omega_n^2 - n^2): a double root touches the imaginary axis without crossing.")
    if mode.damping_rate_1_s == 0.0 and mode.coupling_per_s2 == 0.0:
        notes.append("n = 0 and k_n = 0: the roots +-i omega_n stay on the imaginary axis for every delay.")

    events = []
    at_zero = unstable_roots_delay_free(mode)
    after_zero = at_zero
    for f in freqs:
        taus, first = delay_sequence(f.omega_rad_s, f.rekasius_T_s, tau_max_s)
        for k, tau in enumerate(taus):
            rt = root_tendency(f.omega_rad_s, float(tau), mode)
            if tau == 0.0:
                # n = 0: the delay-free roots +-i omega sit on the axis and leave it by their tendency.
                after_zero += 2 if rt > 0 else 0
                notes.append(
                    f"n = 0: the delay-free roots +-i {f.omega_rad_s:.12g} rad/s lie on the imaginary axis and "
                    f"move {'right' if rt > 0 else 'left'} as the delay grows from 0."
                )
                continue
            events.append((float(tau), f.omega_rad_s, f.rekasius_T_s, rt, first + k))
    events.sort()
    crossings = []
    level = after_zero
    for tau, omega, T, rt, l in events:
        new_level = level + 2 * rt
        crossings.append(Crossing(tau, omega, T, rt, level, new_level, l))
        level = new_level
    return StabilityAnalysis(
        mode=mode,
        tau_max_s=tau_max_s,
        regime=regime,
        unstable_at_zero_delay=at_zero,
        unstable_after_zero_delay=after_zero,
        frequencies=freqs,
        crossings=tuple(crossings),
        zero_root=zero_root,
        notes=tuple(notes),
    )


def minimum_destabilizing_delay(mode: ModeParameters) -> float:
    """The smallest delay tau* (s) with a root in Re s > 0; 0 if unstable at tau = 0+, inf if none.

    Since no root lies in Re s > 0 before it, the first crossing is destabilizing (RT = +1), so
    tau* is the first tau_l >= 0 over the frequencies with RT = +1 (Sec. 3.2-3.4, Table 1 row 1).
    """
    regime, freqs = crossing_frequencies(mode)
    if unstable_roots_delay_free(mode) > 0:
        return 0.0
    best = math.inf
    for f in freqs:
        if f.root_tendency > 0:
            phase = f.phase_rad
            best = min(best, (phase if phase >= 0.0 else phase + 2.0 * math.pi) / f.omega_rad_s)
    return best
