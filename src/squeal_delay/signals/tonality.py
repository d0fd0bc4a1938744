"""Tonality: whether a spectral peak is a prominent tone, by the tone-to-noise ratio of ECMA-418-1 (the method of
ECMA-74's Annex D).

A tone at f0 is compared with the noise in the critical band around it:

- the critical bandwidth ``df_c = 25 + 75 (1 + 1.4 (f0 / 1 kHz)^2)^0.69`` Hz, the band from
  ``f1 = -df_c / 2 + sqrt(df_c^2 + 4 f0^2) / 2`` to ``f2 = f1 + df_c``;
- the tone's power W_t, the power of the peak's bins above the noise under it, and the noise's power W_n, the
  band's density outside the tone's bins times ``df_c``;
- ``TNR = 10 lg(W_t / W_n)``; the tone is prominent when TNR >= 8 dB for f0 >= 1 kHz and
  >= 8 + 8.33 lg(1 kHz / f0) dB below.

ECMA-418-1 defines the method for tones from 89.1 Hz to 11.22 kHz. Brake squeal reaches 16 kHz: above 11.22 kHz the
same formulas are used (an ASSUMPTION, stated wherever the result is shown).

The spectrum is Welch's average of Hann-windowed segments (half overlap) at :data:`RESOLUTION_HZ`; a peak's
frequency is refined by a parabola through the log power of its three highest bins.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ECMA_RANGE_HZ",
    "RESOLUTION_HZ",
    "Tone",
    "critical_band",
    "prominence_criterion_db",
    "power_spectrum",
    "tone_to_noise",
    "tones",
]

#: The spectrum's resolution, Hz (ECMA-418-1 asks for a bandwidth well below the critical band's, 100 Hz at least).
RESOLUTION_HZ = 4.0

#: The range of tone frequencies ECMA-418-1 covers, Hz.
ECMA_RANGE_HZ = (89.1, 11220.0)

#: The half-width of a tone's bins about its peak (a Hann window spreads a tone over about 4 bins).
_TONE_BINS = 3


def critical_band(f0_hz: float) -> tuple[float, float]:
    """The critical band (f1, f2) around a tone at ``f0_hz``, Hz (module doc)."""
    width = 25.0 + 75.0 * (1.0 + 1.4 * (f0_hz / 1000.0) ** 2) ** 0.69
    f1 = -width / 2 + math.sqrt(width * width + 4 * f0_hz * f0_hz) / 2
    return f1, f1 + width


def prominence_criterion_db(f0_hz: float) -> float:
    """The TNR a tone at ``f0_hz`` needs to be prominent, dB (module doc)."""
    return 8.0 if f0_hz >= 1000.0 else 8.0 + 8.33 * math.log10(1000.0 / f0_hz)


def power_spectrum(x, rate_hz: float, resolution_hz: float = RESOLUTION_HZ) -> tuple[np.ndarray, np.ndarray]:
    """Welch's power spectral density of ``x`` (unit^2 / Hz) at ``resolution_hz`` (module doc)."""
    import scipy.signal

    x = np.asarray(x, dtype=float)
    segment = min(len(x), int(round(rate_hz / resolution_hz)))
    f, psd = scipy.signal.welch(x, rate_hz, window="hann", nperseg=segment, noverlap=segment // 2, detrend=False)
    return f, psd


@dataclass(frozen=True)
class Tone:
    """A spectral peak judged as a tone: its frequency (Hz), its power (unit^2, the mean square it adds), the
    tone-to-noise ratio (dB) and whether that makes it prominent."""

    freq_hz: float
    power: float
    tnr_dB: float
    prominent: bool


def _refined(f: np.ndarray, psd: np.ndarray, k: int) -> float:
    if 0 < k < len(psd) - 1 and np.all(psd[k - 1 : k + 2] > 0):
        a, b, c = np.log(psd[k - 1 : k + 2])
        denominator = a - 2 * b + c
        if denominator < 0:
            return float(f[k] + 0.5 * (a - c) / denominator * (f[1] - f[0]))
    return float(f[k])


def tone_to_noise(f: np.ndarray, psd: np.ndarray, peak: int) -> Tone:
    """The tone at bin ``peak`` of the spectrum (``f`` in Hz, ``psd`` in unit^2/Hz), judged by its tone-to-noise
    ratio (module doc)."""
    df = float(f[1] - f[0])
    f0 = _refined(f, psd, peak)
    f1, f2 = critical_band(max(f0, df))
    band = (f >= f1) & (f <= f2)
    lo, hi = max(peak - _TONE_BINS, 0), min(peak + _TONE_BINS + 1, len(psd))
    tone = np.zeros(len(psd), dtype=bool)
    tone[lo:hi] = True
    noise = band & ~tone
    density = float(np.mean(psd[noise])) if np.any(noise) else 0.0
    power = max(float(np.sum(psd[tone]) * df) - density * (hi - lo) * df, 0.0)
    noise_power = density * (f2 - f1)
    if power <= 0:
        tnr = -math.inf
    elif noise_power <= 0:
        tnr = math.inf
    else:
        tnr = 10.0 * math.log10(power / noise_power)
    return Tone(f0, power, tnr, tnr >= prominence_criterion_db(max(f0, df)))


def tones(x, rate_hz: float, low_hz: float = ECMA_RANGE_HZ[0], count: int = 8) -> list[Tone]:
    """The ``count`` strongest spectral peaks of ``x`` above ``low_hz`` and below 0.9 of the Nyquist frequency,
    each judged (:func:`tone_to_noise`), strongest first: a peak is a bin above its neighbours that stands 6 dB
    over the median of the spectrum within its critical band."""
    f, psd = power_spectrum(x, rate_hz)
    inside = np.flatnonzero((f >= low_hz) & (f <= 0.45 * rate_hz))
    if len(inside) < 3:
        return []
    p = psd[inside]
    local = np.flatnonzero((p[1:-1] > p[:-2]) & (p[1:-1] >= p[2:])) + 1
    found = []
    for k in local[np.argsort(-p[local], kind="stable")]:
        i = int(inside[k])
        f1, f2 = critical_band(float(f[i]))
        floor = float(np.median(psd[(f >= f1) & (f <= f2)]))
        if floor > 0 and psd[i] < 4.0 * floor:  # less than 6 dB over its band: no peak to judge
            continue
        if any(abs(t.freq_hz - f[i]) <= _TONE_BINS * (f[1] - f[0]) for t in found):
            continue
        found.append(tone_to_noise(f, psd, i))
        if len(found) >= count:
            break
    return sorted(found, key=lambda t: -t.power)
