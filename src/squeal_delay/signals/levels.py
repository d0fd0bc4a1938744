"""Calibrated sound levels as a sound level meter gives them (IEC 61672-1): a channel in physical units, its
A-weighted signal, and its Fast time-weighted level LAF(t) in dB re 20 µPa, with its maximum LAFmax.

- **Calibration** (:class:`Calibration`): sound pressure in Pa, or in V with a sensitivity in V/Pa; acceleration in
  m/s², or in V with a sensitivity in V/(m/s²).
- **A-weighting** (:func:`a_weighting_db`, :func:`a_weighted`): the analogue response of IEC 61672-1:2013,
  Annex E, Eq. (E.6): poles at f1 = 20.598997 Hz (twice), f2 = 107.65265 Hz, f3 = 737.86223 Hz and
  f4 = 12194.217 Hz (twice), four zeros at 0 Hz, normalized to 0 dB at 1 kHz (A1000 = -2.000 dB). It is applied
  exactly, as the analogue response at each frequency of an FFT, block by block (:class:`AWeighting`: each
  output sample sees :data:`LEAD_S` of input on either side: blocks of any size give the same signal to 1e-8
  of its scale). It is exact up to 0.9 of the Nyquist frequency (:data:`TAPER_FROM`) and tapered
  to zero above. A recursive digital
  filter (the bilinear transform, even oversampled) loses up to 1 dB at 16 kHz at a rate of 51.2 kHz, where
  squeal still lies.
- **Fast time weighting** (:func:`fast_mean_square`): the exponential average of IEC 61672-1 Eq. (3) with time
  constant 0.125 s, exactly as the recursion ``y[n] = y[n-1] + a (x[n]^2 - y[n-1])``, ``a = 1 - exp(-1 / (fs tau))``,
  carried across blocks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError

__all__ = [
    "A_WEIGHTING_POLES_HZ",
    "FAST_S",
    "LEAD_S",
    "P_REF_PA",
    "TAPER_FROM",
    "AWeighting",
    "Calibration",
    "FastLevel",
    "FastLevelMeter",
    "a_weighted",
    "a_weighting_db",
    "a_weighting_response",
    "fast_level",
    "fast_mean_square",
    "physical_values",
    "sound_pressure_pa",
]

#: The reference sound pressure, Pa.
P_REF_PA = 20e-6

#: The Fast time constant, s (IEC 61672-1).
FAST_S = 0.125

#: f1, f2, f3, f4 of IEC 61672-1 Annex E, Hz.
A_WEIGHTING_POLES_HZ = (20.598997, 107.65265, 737.86223, 12194.217)

#: The input each weighted sample sees on either side, s: the A-weighting's impulse response (its slowest poles,
#: double, at 20.6 Hz) and the ringing of its taper near the Nyquist frequency fade within it (blocks of any size
#: agree to 1e-8 of the signal's scale).
LEAD_S = 0.25

#: The fraction of the Nyquist frequency up to which the A-weighting is applied exactly (above it, tapered to 0
#: at the Nyquist frequency): 23 kHz at 51.2 kHz, 19.8 kHz at 44.1 kHz.
TAPER_FROM = 0.9

#: The quantities a channel may hold, with their SI unit.
QUANTITIES = {"sound_pressure": "Pa", "acceleration": "m/s^2"}


#: The units a channel of each quantity may be in, as files name them, with their factor to the SI unit.
QUANTITY_UNITS = {
    "sound_pressure": {"Pa": 1.0, "mPa": 1e-3, "kPa": 1e3},
    "acceleration": {"m/s^2": 1.0, "m/s2": 1.0, "m/s\u00b2": 1.0, "m s^-2": 1.0, "mm/s^2": 1e-3, "g": 9.80665},
}

#: The units a microphone's channel may be in, with their factor to Pa.
PRESSURE_UNITS = QUANTITY_UNITS["sound_pressure"]

#: The units of a channel in volts, with their factor to V.
VOLTAGE_UNITS = {"V": 1.0, "mV": 1e-3}


def physical_values(values, quantity: str, unit: str | None, sensitivity: float | None = None) -> np.ndarray:
    """A transducer's channel in SI units (Pa for ``quantity`` ``"sound_pressure"``, m/s^2 for
    ``"acceleration"``): its numbers in ``unit``, the unit its file names (TDMS ``unit_string``, MDF4 channel
    units; None where the file names none), with the transducer's sensitivity (V/Pa or V/(m/s^2)) for a channel
    in volts.

    A channel in the quantity's units (:data:`QUANTITY_UNITS`) is used as its file says, and refuses a
    sensitivity; one in V (mV) needs it; one of no named unit is in V with a sensitivity and in SI units without.
    Any other unit is refused, naming it.
    """
    if quantity not in QUANTITY_UNITS:
        raise InputError(f"quantity must be one of {', '.join(QUANTITY_UNITS)}, got {quantity!r}", parameter="quantity")
    units = QUANTITY_UNITS[quantity]
    what = "sound pressure" if quantity == "sound_pressure" else "acceleration"
    per = "V/Pa" if quantity == "sound_pressure" else "V/(m/s^2)"
    device = "microphone" if quantity == "sound_pressure" else "accelerometer"
    values = np.asarray(values, dtype=float)
    if unit in units:
        if sensitivity is not None:
            raise InputError(
                f"the file names the channel's unit {unit}: it is {what} already, and takes no sensitivity",
                parameter="sensitivity",
            )
        return values * units[unit]
    if unit in VOLTAGE_UNITS and sensitivity is None:
        raise InputError(
            f"the file names the channel's unit {unit}: give the {device}'s sensitivity in {per}",
            parameter="sensitivity",
        )
    if unit in VOLTAGE_UNITS or (unit is None and sensitivity is not None):
        volts = values * VOLTAGE_UNITS.get(unit or "V", 1.0)
        return Calibration(quantity, "V", sensitivity).to_si(volts)
    if unit is None:
        return values
    raise InputError(
        f"the file names the channel's unit {unit!r}: a channel of {what} is in {', '.join([*units, *VOLTAGE_UNITS])}",
        parameter="unit",
    )


def sound_pressure_pa(values, unit: str | None, sensitivity_V_per_Pa: float | None = None) -> np.ndarray:
    """A microphone's channel in Pa (:func:`physical_values` of sound pressure)."""
    return physical_values(values, "sound_pressure", unit, sensitivity_V_per_Pa)


def _analogue(freq_hz) -> np.ndarray:
    f1, f2, f3, f4 = A_WEIGHTING_POLES_HZ
    s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
    w1, w2, w3, w4 = (2 * np.pi * f for f in (f1, f2, f3, f4))
    return (w4**2 * s**4) / ((s + w1) ** 2 * (s + w2) * (s + w3) * (s + w4) ** 2)


def a_weighting_response(freq_hz) -> np.ndarray:
    """The A-weighting's complex response at ``freq_hz`` (Hz), 1 at 1 kHz (IEC 61672-1 Annex E)."""
    return _analogue(freq_hz) / abs(_analogue(1000.0))


def a_weighting_db(freq_hz) -> np.ndarray:
    """A(f) in dB (IEC 61672-1 Eq. (E.6)): 0 dB at 1 kHz, -19.1 dB at 100 Hz, +1.3 dB at 2.5 kHz, ..."""
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.abs(a_weighting_response(freq_hz)))


@dataclass(frozen=True)
class Calibration:
    """How a channel's numbers become a physical quantity.

    Parameters
    ----------
    quantity : str
        ``"sound_pressure"`` (a microphone) or ``"acceleration"`` (an accelerometer).
    unit : str
        The unit the channel's numbers are in: the quantity's SI unit (Pa, m/s^2), or ``"V"``.
    sensitivity : float, optional
        For a channel in V: V/Pa for sound pressure, V/(m/s^2) for acceleration (> 0).
    """

    quantity: str = "sound_pressure"
    unit: str = "Pa"
    sensitivity: float | None = None

    def __post_init__(self):
        if self.quantity not in QUANTITIES:
            raise InputError(
                f"quantity must be one of {', '.join(QUANTITIES)}, got {self.quantity!r}", parameter="quantity"
            )
        si = QUANTITIES[self.quantity]
        if self.unit not in (si, "V"):
            raise InputError(
                f"an {self.quantity.replace('_', ' ')} channel is in {si} or in V, got {self.unit!r}"
                if self.quantity == "acceleration"
                else f"a sound pressure channel is in {si} or in V, got {self.unit!r}",
                parameter="unit",
            )
        if self.unit == "V":
            s = self.sensitivity
            if s is None or isinstance(s, bool) or not (isinstance(s, (int, float)) and 1e-12 <= s <= 1e6):
                per = "V/Pa" if self.quantity == "sound_pressure" else "V/(m/s^2)"
                raise InputError(  # past these, a pascal's square under- or overflows
                    f"a channel in V needs its sensitivity in {per}, 1e-12 .. 1e6, got {s!r}", parameter="sensitivity"
                )
        elif self.sensitivity is not None:
            raise InputError(
                f"a channel already in {si} takes no sensitivity (got {self.sensitivity!r})", parameter="sensitivity"
            )

    @property
    def si_unit(self) -> str:
        return QUANTITIES[self.quantity]

    def to_si(self, values) -> np.ndarray:
        """The channel's numbers in Pa or m/s^2."""
        values = np.asarray(values, dtype=float)
        return values / self.sensitivity if self.unit == "V" else values


class AWeighting:
    """The A-weighting of a record fed block by block (module doc), in bounded memory.

    :meth:`push` takes the next block of samples and returns the weighted samples that are final so far: each
    output sample needs :data:`LEAD_S` of input on either side of it (the response's impulse response before and
    its ringing at the Nyquist frequency after), so the output runs that far behind the input until
    :meth:`finish` gives the rest. The record is taken as zero before its start and after its end.
    """

    def __init__(self, rate_hz: float):
        self.rate_hz = float(rate_hz)
        self.lead = int(math.ceil(LEAD_S * self.rate_hz))
        self._pending = np.zeros(self.lead)  # the lead before the next output sample, then unfinished input
        self._responses: dict[int, np.ndarray] = {}

    def _response(self, size: int) -> np.ndarray:
        if size not in self._responses:
            if len(self._responses) > 4:
                self._responses.clear()
            f = np.fft.rfftfreq(size, 1.0 / self.rate_hz)
            # exact up to TAPER_FROM of the Nyquist frequency, then a half-cosine down to 0 at it: the response of a
            # real signal must be real there, and a jump would ring for seconds (a tail like 1/n)
            nyquist = self.rate_hz / 2
            u = np.clip((f - TAPER_FROM * nyquist) / ((1 - TAPER_FROM) * nyquist), 0.0, 1.0)
            self._responses[size] = a_weighting_response(f) * 0.5 * (1 + np.cos(np.pi * u))
        return self._responses[size]

    def _weigh(self, count: int) -> np.ndarray:
        import scipy.fft

        size = scipy.fft.next_fast_len(len(self._pending), real=True)
        y = scipy.fft.irfft(scipy.fft.rfft(self._pending, size) * self._response(size), size)
        out = y[self.lead : self.lead + count].copy()
        self._pending = self._pending[count:]
        return out

    def push(self, block) -> np.ndarray:
        """The weighted samples made final by ``block`` (possibly none)."""
        self._pending = np.concatenate([self._pending, np.asarray(block, dtype=float)])
        ready = len(self._pending) - 2 * self.lead
        return self._weigh(ready) if ready > 0 else np.zeros(0)

    def finish(self) -> np.ndarray:
        """The remaining weighted samples (the record taken as zero after its end)."""
        count = len(self._pending) - self.lead
        self._pending = np.concatenate([self._pending, np.zeros(self.lead)])
        return self._weigh(count) if count > 0 else np.zeros(0)


def a_weighted(pressure, rate_hz: float, block_samples: int = 1 << 18) -> np.ndarray:
    """The A-weighted signal of ``pressure`` sampled at ``rate_hz`` (same unit as the input), computed in blocks
    of ``block_samples`` (:class:`AWeighting`)."""
    x = np.asarray(pressure, dtype=float)
    weighting = AWeighting(rate_hz)
    step = max(int(block_samples), 1)
    parts = [weighting.push(x[start : start + step]) for start in range(0, len(x), step)]
    return np.concatenate([*parts, weighting.finish()])


def fast_mean_square(weighted, rate_hz: float, state: float = 0.0) -> tuple[np.ndarray, float]:
    """The Fast time-weighted mean square of ``weighted`` (IEC 61672-1 Eq. (3), tau = 0.125 s), starting from
    ``state`` (the mean square just before the block; 0 at rest); returns it and the state after the block."""
    import scipy.signal

    x = np.asarray(weighted, dtype=float)
    if len(x) == 0:
        return x.copy(), state
    a = 1.0 - math.exp(-1.0 / (rate_hz * FAST_S))
    y, _ = scipy.signal.lfilter([a], [1.0, a - 1.0], x * x, zi=[(1.0 - a) * state])
    return y, float(y[-1])


@dataclass(frozen=True)
class FastLevel:
    """LAF(t) (or LZF(t)) on a grid of ``hop_s``: the largest level within each hop, dB re 20 µPa, at the hop's
    middle; and the largest of all, LAFmax, with the time it is reached."""

    times_s: np.ndarray
    level_dB: np.ndarray
    max_dB: float
    max_time_s: float


class FastLevelMeter:
    """A sound level meter fed block by block: A- (or Z-) weighting, Fast time weighting, the largest level of
    each hop and LAFmax (module doc). :meth:`push` each block of sound pressure in Pa, then :meth:`finish`."""

    def __init__(self, rate_hz: float, hop_s: float = 0.01, weighting: str = "A"):
        if weighting not in ("A", "Z"):
            raise InputError(f"weighting must be A or Z, got {weighting!r}", parameter="weighting")
        self.rate_hz = float(rate_hz)
        self.hop = max(int(round(hop_s * self.rate_hz)), 1)
        self._weighting = AWeighting(rate_hz) if weighting == "A" else None
        self._state = 0.0
        self._done = 0  # samples time-weighted so far
        self._carry = np.zeros(0)  # mean squares of an unfinished hop
        self._peaks: list[np.ndarray] = []
        self._best, self._best_at = -math.inf, 0

    def _take(self, weighted: np.ndarray) -> None:
        ms, self._state = fast_mean_square(weighted, self.rate_hz, self._state)
        if len(ms):
            k = int(np.argmax(ms))
            if ms[k] > self._best:
                self._best, self._best_at = float(ms[k]), self._done + k
        self._done += len(ms)
        ms = np.concatenate([self._carry, ms])
        whole = len(ms) // self.hop * self.hop
        if whole:
            self._peaks.append(ms[:whole].reshape(-1, self.hop).max(axis=1))
        self._carry = ms[whole:]

    def push(self, pressure_pa) -> None:
        block = np.asarray(pressure_pa, dtype=float)
        self._take(self._weighting.push(block) if self._weighting is not None else block)

    def finish(self) -> FastLevel:
        if self._weighting is not None:
            self._take(self._weighting.finish())
        peaks = list(self._peaks) + ([self._carry.max(keepdims=True)] if len(self._carry) else [])
        ms = np.concatenate(peaks) if peaks else np.zeros(0)
        with np.errstate(divide="ignore"):
            level = 10.0 * np.log10(ms / P_REF_PA**2)
        peak = 10.0 * math.log10(self._best / P_REF_PA**2) if self._best > 0 else -math.inf
        times = (np.arange(len(ms)) * self.hop + self.hop / 2) / self.rate_hz
        return FastLevel(times, level, peak, self._best_at / self.rate_hz)


def fast_level(
    pressure_pa, rate_hz: float, hop_s: float = 0.01, block_samples: int = 1 << 18, weighting: str = "A"
) -> FastLevel:
    """The Fast time-weighted level of sound pressure ``pressure_pa`` (Pa), A-weighted (LAF) or not (``"Z"``,
    LZF), in dB re 20 µPa (:class:`FastLevelMeter`, fed in blocks of ``block_samples``)."""
    x = np.asarray(pressure_pa, dtype=float)
    meter = FastLevelMeter(rate_hz, hop_s, weighting)
    step = max(int(block_samples), 1)
    for start in range(0, len(x), step):
        meter.push(x[start : start + step])
    return meter.finish()
