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

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeArrays, ModeParameters, root_velocity

__all__ = [
    "REGIMES",
    "MAX_CROSSINGS",
    "CrossingFrequency",
    "Crossing",
    "StabilityAnalysis",
    "crossing_frequencies",
    "delay_sequence",
    "root_tendency",
    "unstable_roots_delay_free",
    "analyse",
    "minimum_destabilizing_delay",
    "minimum_delay",
    "unstable_count_grid",
    "unstable_at_zero_delay",
    "crossing_delay_curves",
    "squared_crossing_frequencies",
    "rekasius_T",
    "first_delay",
]

_EPS = np.finfo(float).eps

#: The most crossings :func:`analyse` lists (each is a row of the table; 200 000 take about 150 MB).
MAX_CROSSINGS = 200_000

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
            raise InputError(f"delay_s must lie in [0, {self.tau_max_s!r}] s for this analysis", parameter="delay_s")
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


def squared_crossing_frequencies(omega_n_sq, damping_rate_1_s, coupling_per_s2):
    """Positive roots omega^2 of |omega_n^2 - omega^2 + 2 i n omega| = |k_n|, elementwise over arrays.

    ``omega^2 = omega_n^2 - 2 n^2 +- sqrt(k_n^2 - 4 n^2 (omega_n^2 - n^2))`` (Sec. 2.2 step 3), the smaller by
    Vieta's product to avoid cancellation. Returns ``(w2_minus, w2_plus, double_root)``: the two squares
    (rad^2/s^2, NaN where that crossing frequency does not exist) and a mask of the double-root boundary,
    where the discriminant is zero to rounding and the roots touch the axis without crossing. At
    |k_n| = omega_n^2 the smaller root is omega = 0, which is no crossing (for k_n = omega_n^2 it is the
    root s = 0 present at every delay), and is dropped.
    """
    wn2, n, kn = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (omega_n_sq, damping_rate_1_s, coupling_per_s2))
    )
    a = wn2 - 2.0 * n * n
    disc = kn * kn - 4.0 * n * n * (wn2 - n * n)
    tol = 16.0 * _EPS * np.maximum(np.maximum(kn * kn, 4.0 * n * n * wn2), 4.0 * n**4)
    double = np.abs(disc) <= tol
    crossing = disc > tol
    w_plus = a + np.sqrt(np.where(crossing, disc, 0.0))
    w_plus = np.where(crossing & (w_plus > 0.0), w_plus, np.nan)
    with np.errstate(invalid="ignore"):
        w_minus = (wn2 - kn) * (wn2 + kn) / w_plus
        degenerate = np.abs(np.abs(kn) - wn2) <= 4.0 * _EPS * wn2
        w_minus = np.where(degenerate | ~(w_minus > 0.0), np.nan, w_minus)
    return w_minus, w_plus, double


def rekasius_T(omega_rad_s, omega_n_sq, damping_rate_1_s, coupling_per_s2):
    """T of Eq. (3) at s = i omega, elementwise, by whichever of its two equivalent forms is better conditioned.

    The imaginary part of (3) gives ``T (omega_n^2 - omega^2 + k_n) = -2 n``, the real part
    ``omega_n^2 - omega^2 - k_n = 2 n omega^2 T``. For n = 0 the result is 0 or +-inf (the latter where
    exp(-i omega tau) = -1, reached by the substitution only in the limit).
    """
    w, wn2, n, kn = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (omega_rad_s, omega_n_sq, damping_rate_1_s, coupling_per_s2))
    )
    w2 = w * w
    p = wn2 - w2 + kn
    q = wn2 - w2 - kn
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        from_p = -2.0 * n / p + 0.0  # + 0.0 turns -0.0 into 0.0
        from_q = np.where(n == 0.0, np.copysign(np.inf, q), q / (2.0 * n * w2))
    return np.where(np.abs(p) >= np.abs(q), from_p, from_q)


def first_delay(omega_rad_s, rekasius_T_s):
    """The first tau_l >= 0 of the sequence tau_l = 2/omega [atan(omega T) + l pi] (s), elementwise."""
    phase = 2.0 * np.arctan(np.asarray(omega_rad_s) * np.asarray(rekasius_T_s))
    return np.where(phase >= 0.0, phase, phase + 2.0 * np.pi) / omega_rad_s


def _squared_frequencies(mode: ModeParameters) -> tuple[str, list[float]]:
    w_minus, w_plus, double = squared_crossing_frequencies(
        mode.natural_frequency_rad_s**2, mode.damping_rate_1_s, mode.coupling_per_s2
    )
    if bool(double):
        return "double_root", []
    squares = [float(w) for w in (w_minus, w_plus) if np.isfinite(w)]
    regime = {2: "two_frequencies", 1: "one_frequency", 0: "no_crossing"}[len(squares)]
    return regime, squares


def _rekasius_T(omega: float, mode: ModeParameters) -> float:
    wn2 = mode.natural_frequency_rad_s**2
    return float(rekasius_T(omega, wn2, mode.damping_rate_1_s, mode.coupling_per_s2))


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
        pairs.append(CrossingFrequency(omega, T, root_tendency(omega, float(first_delay(omega, T)), mode)))
    return regime, tuple(pairs)


def analyse(mode: ModeParameters, tau_max_s: float) -> StabilityAnalysis:
    """Run the direct method of Sec. 2.2 on ``mode`` for 0 <= tau <= tau_max_s (s, > 0).

    Returns the crossings in ascending delay with the number of unstable roots on each side,
    i.e. the paper's Table 1 (Sec. 3.1) for any mode.
    """
    tau_max_s = float(tau_max_s)
    if not (math.isfinite(tau_max_s) and tau_max_s > 0.0):
        raise InputError(f"tau_max_s must be a finite number > 0, got {tau_max_s!r}", parameter="tau_max_s")
    regime, freqs = crossing_frequencies(mode)
    expected = sum(tau_max_s * f.omega_rad_s / (2.0 * math.pi) + 1.0 for f in freqs)
    if expected > MAX_CROSSINGS:
        per_second = sum(f.omega_rad_s / (2.0 * math.pi) for f in freqs)
        raise InputError(
            f"tau_max_s = {tau_max_s:g} s would list about {expected:.3g} crossings for this mode (at most "
            f"{MAX_CROSSINGS:g}): use tau_max_s <= {MAX_CROSSINGS / per_second:.3g} s",
            parameter="tau_max_s",
        )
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

    See :func:`minimum_delay` (this is its scalar form for one mode).
    """
    tau, _ = minimum_delay(ModeArrays.of(mode))
    return float(tau[0])


def minimum_delay(modes: ModeArrays):
    """Minimum destabilizing delay tau* (s) and onset frequency f* (Hz), elementwise over ``modes`` (Sec. 3.2-3.4).

    Closed form, no root solving: with no root in Re s > 0 before it, the first crossing must be
    destabilizing, and by the invariance of the root tendency only the larger crossing frequency
    omega_+ destabilizes; so tau* is the first tau_l >= 0 of omega_+ and f* = omega_+ / (2 pi).
    tau* = 0 (f* NaN) where the model is unstable already at tau = 0 (k_n > omega_n^2);
    tau* = inf (f* NaN) where no delay destabilizes it (no omega_+).
    """
    wn2, n, kn = modes.omega_n_sq, modes.damping_rate_1_s, modes.coupling_per_s2
    _, w_plus, _ = squared_crossing_frequencies(wn2, n, kn)
    omega = np.sqrt(w_plus)
    with np.errstate(invalid="ignore"):
        tau = first_delay(omega, rekasius_T(omega, wn2, n, kn))
    unstable_now = unstable_at_zero_delay(modes)
    exists = np.isfinite(omega)
    tau = np.where(unstable_now, 0.0, np.where(exists, tau, np.inf))
    onset = np.where(unstable_now | ~exists, np.nan, omega / (2.0 * np.pi))
    return tau, onset


def unstable_at_zero_delay(modes: ModeArrays) -> np.ndarray:
    """Whether the delay-free polynomial has a root in Re s > 0 (k_n > omega_n^2, not within rounding of it)."""
    wn2, kn = modes.omega_n_sq, modes.coupling_per_s2
    return (kn > wn2) & (np.abs(kn - wn2) > 4.0 * _EPS * wn2)


#: Cells per block of :func:`unstable_count_grid`: 2**16 doubles, half a megabyte per temporary.
_GRID_CHUNK = 1 << 16


def unstable_count_grid(delays_s, modes: ModeArrays):
    """Roots in Re s > 0 on a grid: one row per mode of ``modes`` (1-D), one column per delay.

    Exact from the crossing sequences (Sec. 2.2 step 6), vectorized: the count is the delay-free count plus
    twice the number of ``omega_+`` crossings below tau, less twice the number of ``omega_-`` crossings below tau.
    A delay exactly at a crossing gets the count of the interval before it.
    """
    tau = np.asarray(delays_s, dtype=float)[None, :]
    modes = modes.atleast_1d()
    rows = max(1, _GRID_CHUNK // max(tau.shape[1], 1))
    if len(modes) > rows:  # in blocks of rows, so that the temporaries stay in cache (same numbers)
        return np.concatenate(
            [unstable_count_grid(tau[0], modes[k : k + rows]) for k in range(0, len(modes), rows)], axis=0
        )
    wn2, n, kn = modes.omega_n_sq, modes.damping_rate_1_s, modes.coupling_per_s2
    w_minus, w_plus, _ = squared_crossing_frequencies(wn2, n, kn)
    count = (kn > wn2).astype(np.int64)[:, None] * np.ones_like(tau, dtype=np.int64)
    for w2, sign in ((w_plus, 1), (w_minus, -1)):
        omega = np.sqrt(w2)
        with np.errstate(invalid="ignore"):
            phase = 2.0 * np.arctan(omega * rekasius_T(omega, wn2, n, kn))
        # first index l0: 1 for a negative phase; for phase 0 (n = 0) a stabilizing pair starts on the axis
        # at tau = 0 and moves left, so it is not counted (as in analyse()).
        l0 = np.where((phase < 0.0) | ((phase == 0.0) & (sign < 0)), 1, 0)
        with np.errstate(invalid="ignore"):
            x = (omega[:, None] * tau - phase[:, None]) / (2.0 * np.pi)
            crossed = np.maximum(np.ceil(x) - l0[:, None], 0.0)
        count += sign * 2 * np.where(np.isfinite(crossed), crossed, 0.0).astype(np.int64)
    return count


def crossing_delay_curves(modes: ModeArrays, tau_max_s: float):
    """The crossing delays tau_l over a 1-D array of modes (a parameter axis), for drawing over a chart.

    Returns a list of ``(root_tendency, l, delays)`` with ``delays`` an array over the modes (NaN where
    that crossing does not exist or lies beyond tau_max_s), for every l that appears below tau_max_s.
    """
    modes = modes.atleast_1d()
    wn2, n, kn = modes.omega_n_sq, modes.damping_rate_1_s, modes.coupling_per_s2
    w_minus, w_plus, _ = squared_crossing_frequencies(wn2, n, kn)
    curves = []
    for w2, rt in ((w_plus, 1), (w_minus, -1)):
        omega = np.sqrt(w2)
        with np.errstate(invalid="ignore"):
            phase = 2.0 * np.arctan(omega * rekasius_T(omega, wn2, n, kn))
            l_max = np.nanmax(np.floor((omega * tau_max_s - phase) / (2.0 * np.pi)), initial=-1)
        for l in range(0, int(l_max) + 1):
            with np.errstate(invalid="ignore"):
                delays = (phase + 2.0 * np.pi * l) / omega
            delays = np.where((delays > 0.0) & (delays <= tau_max_s), delays, np.nan)
            if np.any(np.isfinite(delays)):
                curves.append((rt, l, delays))
    return curves
