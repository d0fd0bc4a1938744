"""Frequency, growth and time-frequency metrics of signals (paper Sec. 5; Sec. 4.1 for fits of linear runs).

Estimators
----------
* :func:`spectrogram` - short-time power spectra by ``scipy.signal.ShortTimeFFT`` (Hann window), and
  :func:`ridge` - the peak frequency of each frame, refined by a parabola through the log power of the
  peak bin and its neighbours.
* :func:`hilbert_frequency` - band-pass (zero-phase Butterworth) then the analytic signal: the envelope
  is its magnitude, the instantaneous frequency the derivative of its unwrapped phase over 2 pi.
* :func:`zero_crossing_frequency` - one frequency per cycle from the upward zero crossings of the
  band-passed signal (linear interpolation between samples).

Metrics (:func:`squeal_delay.signals.events.tf_metrics`; the definitions are also in docs/timefrequency.md)
-----------------------------------------------------------------------------------------------------------
With A(t) the smoothed Hilbert envelope and f(t) the Hilbert instantaneous frequency of the band-passed
signal (band f_c (1 +- 0.25), f_c the median spectrogram ridge over the frames within 6 dB of the loudest):

* the burst is the loudest squeal event of :mod:`squeal_delay.signals.events`, over its extent; noise floor eta: the
  mean envelope of the band's broadband noise, estimated across frequency (not from quiet stretches, which a
  sustained squeal does not have).
* bounded level A_b: the median of A over the samples with A >= 0.7 max A.
* plateau: the longest stretch with A >= 0.8 A_b (gaps under 5 ms closed).
* growth window: the last stretch before the plateau with max(10 eta, 0.05 A_b) <= A <= 0.5 A_b, at least
  5 ms long (the lower bound keeps the noise, whose frequencies centre on the band, from biasing f).
* ``t_bounded_s``: where the least-squares line through ln A on the growth window reaches ln A_b.
* the frequency over a window is the slope of a least-squares line through the unwrapped phase of the
  analytic signal, over 2 pi: the window's mean instantaneous frequency, robust to the heavy tails that noise
  gives the pointwise instantaneous frequency where the level is low.
* ``f_grow_hz``: the frequency over the growth window.
* ``f_bounded_hz``: the frequency over the middle 80% of the plateau.
* ``drop_rel``: (f_grow - f_bounded) / f_grow.
* fade window: the first stretch after the plateau with max(10 eta, 0.1 A_b) <= A <= 0.5 A_b, at least 5 ms
  long; ``f_fade_hz``: the frequency over it.
* ``asymmetry``: over the middle 80% of the plateau, the median positive peak over the median negative
  peak of each cycle, both measured from the quiet baseline (the median of the signal where it is not
  active), on the signal low-passed at 3.5 f_c (which keeps the waveform's harmonics, not the broadband
  noise).

A metric the signal does not show is None, with the reason in ``reasons``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from squeal_delay.errors import InputError

__all__ = [
    "METRIC_KEYS",
    "fit_damped_sinusoid",
    "psd_peak_frequency",
    "Spectrogram",
    "MAX_SPECTROGRAM_VALUES",
    "RidgeTrack",
    "ridge_track",
    "spectrogram_values",
    "check_spectrogram_size",
    "check_window",
    "spectrogram",
    "ridge",
    "bandpass",
    "hilbert_frequency",
    "zero_crossing_frequency",
    "TimeFrequencyView",
    "timefreq_view",
    "TFMetrics",
    "COMPARISON_COLUMNS",
    "compare_metrics",
]

#: The metric names, in the order the CLI and the tables give them.
METRIC_KEYS = ("f_grow_hz", "f_bounded_hz", "drop_rel", "t_bounded_s", "f_fade_hz", "asymmetry")


def fit_damped_sinusoid(t_s, x) -> tuple[float, float]:
    """Growth rate sigma (1/s) and frequency f (Hz) of x(t) ~ A exp(sigma t) cos(2 pi f t + phi).

    By linear prediction: a single damped sinusoid sampled at a uniform step h obeys
    x[k+1] = c1 x[k] + c2 x[k-1] exactly, with c1 = 2 exp(sigma h) cos(omega h), c2 = -exp(2 sigma h);
    c1 and c2 are fitted by least squares over the whole record (scaled, so any amplitude works).
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x, dtype=float)
    if len(t) < 8:
        raise InputError("need at least 8 samples to fit a damped sinusoid")
    h = float(np.mean(np.diff(t)))
    if not np.allclose(np.diff(t), h, rtol=1e-6, atol=0):
        raise InputError("the samples must be evenly spaced in time")
    scale = np.max(np.abs(x))
    if not (math.isfinite(scale) and scale > 0):
        raise InputError("the signal must be finite and not all zero")
    y = x / scale
    A = np.column_stack([y[1:-1], y[:-2]])
    (c1, c2), *_ = np.linalg.lstsq(A, y[2:], rcond=None)
    if not c2 < 0:
        raise InputError("the record is not a damped or growing oscillation")
    r = math.sqrt(-c2)
    sigma = math.log(r) / h
    omega = math.acos(max(-1.0, min(1.0, c1 / (2.0 * r)))) / h
    return sigma, omega / (2.0 * math.pi)


def psd_peak_frequency(t_s, x, resolution_hz: float = 0.1, min_hz: float = 20.0) -> float:
    """Frequency (Hz) of the peak of the power spectral density above ``min_hz`` (Hann-windowed periodogram,
    zero-padded to ``resolution_hz`` bins, peak refined by a parabola through the log-power of its three bins).

    ``min_hz`` keeps the peak search off the low-frequency leakage of a strongly growing envelope."""
    from scipy import signal

    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x, dtype=float)
    fs = 1.0 / float(np.mean(np.diff(t)))
    nfft = int(2 ** math.ceil(math.log2(max(len(x), fs / resolution_hz))))
    f, p = signal.periodogram(x - x.mean(), fs=fs, window="hann", nfft=nfft, detrend=False)
    lo = max(int(np.searchsorted(f, min_hz)), 1)
    k = int(np.argmax(p[lo:-1])) + lo
    return float(f[k] + _parabola_offset(p[k - 1 : k + 2]) * (f[1] - f[0]))


def _parabola_offset(three) -> float:
    """Offset (in bins, within +-0.5) of the vertex of the parabola through log power at bins -1, 0, +1."""
    a, b, c = np.log(np.asarray(three, dtype=float) + 1e-300)
    den = a - 2.0 * b + c
    return float(np.clip(0.5 * (a - c) / den, -0.5, 0.5)) if den < 0 else 0.0


# --- spectrograms --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Spectrogram:
    """Power spectral density (unit^2/Hz) over time: ``power[i, j]`` at frequency ``f_hz[i]``, time ``t_s[j]``."""

    t_s: np.ndarray
    f_hz: np.ndarray
    power: np.ndarray


#: The most values a spectrogram may hold (frequency bins x frames): 2.5e7 doubles, 200 MB.
MAX_SPECTROGRAM_VALUES = 25_000_000


def spectrogram_values(
    samples: int, sampling_rate_hz: float, window_s: float, hop_s: float, zero_pad: int = 4
) -> float:
    """How many values :func:`spectrogram` would hold for a signal of ``samples`` samples (bins x frames)."""
    n = window_s * sampling_rate_hz
    hop = max(hop_s * sampling_rate_hz, 1.0)
    return (zero_pad * n / 2 + 1) * (samples / hop + 1)


def check_window(samples: int, sampling_rate_hz: float, window_s: float) -> None:
    """Refuse a window of ``window_s`` (s) that holds fewer than 8 samples at ``sampling_rate_hz`` (Hz), or more
    than the ``samples`` of the signal."""
    n = window_s * sampling_rate_hz
    if n < 8:
        raise InputError(
            f"a {window_s:g} s window holds {n:.3g} samples at {sampling_rate_hz:g} Hz (at least 8 are needed): is "
            "the sampling rate right (a time column in ms rather than s gives a rate 1000 times too low)?",
            parameter="window_s",
        )
    if n > samples:
        raise InputError(
            f"the {window_s:g} s window is longer than the signal ({samples / sampling_rate_hz:g} s)",
            parameter="window_s",
        )


def check_spectrogram_size(samples: int, sampling_rate_hz: float, window_s: float, hop_s: float) -> None:
    """Refuse a spectrogram past :data:`MAX_SPECTROGRAM_VALUES`, saying which hop would do (and a window that
    :func:`check_window` refuses)."""
    check_window(samples, sampling_rate_hz, window_s)
    size = spectrogram_values(samples, sampling_rate_hz, window_s, hop_s)
    if not size <= MAX_SPECTROGRAM_VALUES:
        bins = 4 * window_s * sampling_rate_hz / 2 + 1
        frames = MAX_SPECTROGRAM_VALUES / bins - 1
        advice = f"a hop of at least {samples / frames / sampling_rate_hz:.3g} s" if frames >= 1 else "a shorter window"
        raise InputError(
            f"a spectrogram with a {window_s:g} s window every {hop_s:g} s of this {samples / sampling_rate_hz:g} s "
            f"signal would hold {size:.3g} values ({size * 8 / 1e9:.3g} GB; at most {MAX_SPECTROGRAM_VALUES:g}): use "
            f"{advice}",
            parameter="hop_s",
        )


def spectrogram(x, sampling_rate_hz: float, window_s: float, hop_s: float, zero_pad: int = 4) -> Spectrogram:
    """Short-time PSD by ``scipy.signal.ShortTimeFFT`` with a Hann window of ``window_s`` seconds, every ``hop_s``.

    The FFT is zero-padded ``zero_pad`` times (finer bins for the ridge; the resolution stays 1/window_s).
    Only frames that lie wholly inside the signal are kept.
    """
    from scipy import signal

    x = np.asarray(x, dtype=float)
    check_spectrogram_size(len(x), sampling_rate_hz, window_s, hop_s)
    n = int(round(window_s * sampling_rate_hz))
    hop = max(int(round(hop_s * sampling_rate_hz)), 1)
    if n < 8 or n > len(x):
        raise InputError(
            f"the window ({window_s} s = {n} samples) must be between 8 samples and the signal length",
            parameter="window_s",
        )
    sft = signal.ShortTimeFFT(
        signal.windows.hann(n, sym=False), hop=hop, fs=sampling_rate_hz, mfft=zero_pad * n, scale_to="psd"
    )
    first, last = sft.lower_border_end[1], sft.upper_border_begin(len(x))[1]  # slice indices, not columns
    if last <= first:
        raise InputError(
            f"no {window_s:g} s window every {hop_s:g} s lies wholly inside this {len(x) / sampling_rate_hz:g} s "
            "signal: use a longer signal or a shorter window",
            parameter="window_s",
        )
    power = _frame_power(x, sft.win, hop, zero_pad * n, first, last)  # sft.spectrogram's, byte for byte
    return Spectrogram(sft.t(len(x), p0=first, p1=last), sft.f, power)


#: Frames whose FFTs :func:`_frame_power` takes at once.
_FFT_BATCH = 256


def _frame_power(x: np.ndarray, win: np.ndarray, hop: int, mfft: int, p0: int, p1: int) -> np.ndarray:
    """``ShortTimeFFT(win, hop, mfft=mfft).spectrogram(x, p0=p0, p1=p1)`` (one-sided FFT, no phase shift), byte for
    byte, with the frames' FFTs taken as one batch where scipy takes them one frame at a time in Python: the same
    slices (zero-padded past the signal's ends), windowed, padded to ``mfft``, rotated by half the window and
    transformed along the last axis (``tests/signals/test_timefreq.py`` compares the two)."""
    from numpy.lib.stride_tricks import sliding_window_view
    from scipy import fft

    m, count = len(win), p1 - p0
    mid = m // 2
    k0 = p0 * hop - mid
    k1 = k0 + count * hop + m
    x1 = np.pad(x[max(k0, 0) : min(k1, len(x))], (-min(k0, 0), max(k1 - len(x), 0)))
    frames = sliding_window_view(x1, m)[::hop][:count]
    power = np.empty((mfft // 2 + 1, count))
    buf = np.zeros((min(count, _FFT_BATCH), mfft))  # a batch of frames at a time: memory for one batch
    for a in range(0, count, _FFT_BATCH):
        b = min(a + _FFT_BATCH, count)
        windowed = frames[a:b] * win
        buf[: b - a, : m - mid] = windowed[:, mid:]  # the window rotated by half its length, as scipy rolls it
        buf[: b - a, mfft - mid :] = windowed[:, :mid]
        spectra = fft.rfft(buf[: b - a], n=mfft, axis=-1).T
        power[:, a:b] = spectra.real**2 + spectra.imag**2
    return power


def butter_sos(order: int, cutoff_hz: float | tuple[float, float], btype: str, sampling_rate_hz: float) -> np.ndarray:
    """``scipy.signal.butter(order, cutoff_hz, btype, fs=sampling_rate_hz, output="sos")``, designed once per
    argument set (an event search designs the same band-pass for every candidate it looks at); a copy each call."""
    return _butter_sos(order, cutoff_hz, btype, sampling_rate_hz).copy()


@lru_cache(maxsize=256)
def _butter_sos(order, cutoff_hz, btype, sampling_rate_hz) -> np.ndarray:
    from scipy import signal

    return signal.butter(order, cutoff_hz, btype=btype, fs=sampling_rate_hz, output="sos")


def ridge(spec: Spectrogram, f_min_hz: float = 0.0, f_max_hz: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
    """Peak frequency (Hz, parabola-refined) and its power, frame by frame, within [f_min_hz, f_max_hz]."""
    band = np.nonzero((spec.f_hz >= f_min_hz) & (spec.f_hz <= f_max_hz))[0]
    lo, hi = max(band[0], 1), min(band[-1], len(spec.f_hz) - 2)
    sub = spec.power[lo : hi + 1]
    k = np.argmax(sub, axis=0) + lo
    df = spec.f_hz[1] - spec.f_hz[0]
    cols = np.arange(spec.power.shape[1])
    offsets = np.array([_parabola_offset(spec.power[kk - 1 : kk + 2, j]) for kk, j in zip(k, cols)])
    return spec.f_hz[k] + offsets * df, spec.power[k, cols]


#: Spectrogram values computed at a time by :func:`ridge_track` (frequency bins x frames): 32 MB.
_TRACK_BLOCK_VALUES = 4_000_000


@dataclass(frozen=True)
class RidgeTrack:
    """A spectrogram's ridge within a band, frame by frame: the time (s), the peak's frequency (Hz, parabola-refined)
    and power spectral density (unit^2/Hz), and the median density over the band's bins."""

    t_s: np.ndarray
    f_hz: np.ndarray
    power: np.ndarray
    band_median: np.ndarray


def ridge_track(
    x, sampling_rate_hz: float, window_s: float, hop_s: float, f_min_hz: float, f_max_hz: float, zero_pad: int = 4
) -> RidgeTrack:
    """:func:`ridge` of :func:`spectrogram` within [f_min_hz, f_max_hz], and each frame's median density there.

    The spectrogram is computed a block of frames at a time and only these four numbers per frame are kept, so a
    record of any length needs memory for its samples and one block (the frames are those :func:`spectrogram`
    keeps, each the same bytes as its: :func:`_frame_power` takes their FFTs in batches, where scipy takes them one
    at a time).
    """
    from scipy import signal

    x = np.asarray(x, dtype=float)
    n = int(round(window_s * sampling_rate_hz))
    hop = max(int(round(hop_s * sampling_rate_hz)), 1)
    if n < 8 or n > len(x):
        raise InputError(
            f"the window ({window_s} s = {n} samples) must be between 8 samples and the signal length",
            parameter="window_s",
        )
    sft = signal.ShortTimeFFT(
        signal.windows.hann(n, sym=False), hop=hop, fs=sampling_rate_hz, mfft=zero_pad * n, scale_to="psd"
    )
    first, last = sft.lower_border_end[1], sft.upper_border_begin(len(x))[1]
    f_hz = sft.f
    band = np.nonzero((f_hz >= f_min_hz) & (f_hz <= f_max_hz))[0]
    lo, hi = max(band[0], 1), min(band[-1], len(f_hz) - 2)
    df = f_hz[1] - f_hz[0]
    step = max(_TRACK_BLOCK_VALUES // len(f_hz), 1)
    frequency, power, median = [], [], []
    for p0 in range(first, last, step):
        block = _frame_power(x, sft.win, hop, zero_pad * n, p0, min(p0 + step, last))
        k = np.argmax(block[lo : hi + 1], axis=0) + lo
        cols = np.arange(block.shape[1])
        offsets = np.array([_parabola_offset(block[kk - 1 : kk + 2, j]) for kk, j in zip(k, cols)])
        frequency.append(f_hz[k] + offsets * df)
        power.append(block[k, cols])
        median.append(np.median(block[band], axis=0))
    joined = [np.concatenate(a) if a else np.empty(0) for a in (frequency, power, median)]
    return RidgeTrack(sft.t(len(x), p0=first, p1=last), *joined)


# --- instantaneous frequency -------------------------------------------------------------------------------


def bandpass(x, sampling_rate_hz: float, f_lo_hz: float, f_hi_hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth band-pass (second-order sections, forward and backward).

    The ends are padded by odd extension over 20 ms (or the whole signal if shorter), which continues an
    oscillation smoothly and keeps the filter's start-up transient off the ends of the record.
    """
    from scipy import signal

    x = np.asarray(x, dtype=float)
    sos = butter_sos(order, (float(f_lo_hz), float(f_hi_hz)), "bandpass", float(sampling_rate_hz))
    return signal.sosfiltfilt(sos, x, padtype="odd", padlen=min(len(x) - 1, int(0.02 * sampling_rate_hz)))


def hilbert_frequency(x_band, sampling_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Envelope and instantaneous frequency (Hz) of a band-passed signal, from its analytic signal."""
    from scipy import signal

    z = signal.hilbert(np.asarray(x_band, dtype=float))
    phase = np.unwrap(np.angle(z))
    return np.abs(z), np.gradient(phase) * sampling_rate_hz / (2.0 * np.pi)


def zero_crossing_frequency(x_band, sampling_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """One frequency per cycle (Hz) at the middle of each cycle (s), from upward zero crossings."""
    x = np.asarray(x_band, dtype=float)
    k = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    t_cross = (k + x[k] / (x[k] - x[k + 1])) / sampling_rate_hz
    period = np.diff(t_cross)
    return 0.5 * (t_cross[:-1] + t_cross[1:]), 1.0 / period


@dataclass(frozen=True, eq=False)
class TimeFrequencyView:
    """What Figs 22, 23 draw: the spectrogram band around the squeal with its ridge, and the instantaneous
    frequency (Hilbert and zero crossings) near the bounding time, all computed here (the figure only draws)."""

    spectrogram_t_s: np.ndarray
    spectrogram_f_hz: np.ndarray
    power_db: np.ndarray
    ridge_t_s: np.ndarray
    ridge_f_hz: np.ndarray
    hilbert_t_s: np.ndarray
    hilbert_f_hz: np.ndarray
    crossings_t_s: np.ndarray
    crossings_f_hz: np.ndarray
    window_s: float


def timefreq_view(
    values, sampling_rate_hz: float, metrics: dict, window_s: float, hop_s: float, detail_halfwidth_s: float
) -> TimeFrequencyView:
    """The data of a time-frequency figure: the spectrogram within +-15% of the metrics' centre frequency and
    its ridge (frames within 40 dB of the loudest), and the instantaneous frequency of the band-passed signal
    (+-25%) within ``detail_halfwidth_s`` of the bounding time, where the envelope exceeds 5% of its peak."""
    fs = sampling_rate_hz
    f_c = metrics["details"]["center_freq_hz"]
    values = np.asarray(values, dtype=float)
    values = values / _power_of_two_scale(values)  # the figure shows levels relative to the loudest
    spec = spectrogram(values, fs, window_s, hop_s)
    f_lo, f_hi = 0.85 * f_c, 1.15 * f_c
    f_ridge, p_ridge = ridge(spec, f_lo, f_hi)
    band = bandpass(values, fs, 0.75 * f_c, 1.25 * f_c)
    env, f_inst = hilbert_frequency(band, fs)
    tz, fz = zero_crossing_frequency(band, fs)
    t = np.arange(len(values)) / fs
    t_b = metrics.get("t_bounded_s") or float(t[np.argmax(env)])
    sel = (spec.f_hz >= f_lo) & (spec.f_hz <= f_hi)
    loud = p_ridge >= 1e-4 * p_ridge.max()
    near = (t >= t_b - detail_halfwidth_s) & (t <= t_b + detail_halfwidth_s) & (env > 0.05 * env.max())
    keepz = (tz >= t_b - detail_halfwidth_s) & (tz <= t_b + detail_halfwidth_s)
    keepz &= np.interp(tz, t, env) > 0.05 * env.max()
    return TimeFrequencyView(
        spectrogram_t_s=spec.t_s,
        spectrogram_f_hz=spec.f_hz[sel],
        power_db=10 * np.log10(spec.power[sel] + 1e-30),
        ridge_t_s=spec.t_s[loud],
        ridge_f_hz=f_ridge[loud],
        hilbert_t_s=t[near],
        hilbert_f_hz=f_inst[near],
        crossings_t_s=tz[keepz],
        crossings_f_hz=fz[keepz],
        window_s=window_s,
    )


# --- the metrics -------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TFMetrics:
    """The metrics of one signal (see the module docstring); None where the signal does not show one."""

    values: dict
    reasons: dict = field(default_factory=dict)
    details: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-ready: every metric key, and ``reasons`` for the ones that are null."""
        out = {k: self.values.get(k) for k in METRIC_KEYS}
        out["reasons"] = {k: v for k, v in self.reasons.items() if out.get(k) is None}
        return out


def _power_of_two_scale(x: np.ndarray) -> float:
    """1, or for a signal whose peak lies outside 1e-100..1e100 the power of two that brings it near 1: squared
    in a spectrogram such a signal would overflow or underflow. A power of two scales every result exactly."""
    peak = float(np.max(np.abs(x))) if len(x) else 0.0
    if peak == 0.0 or 1e-100 <= peak <= 1e100:
        return 1.0
    return 2.0 ** round(math.log2(peak))


#: Columns of :func:`compare_metrics`'s rows.
COMPARISON_COLUMNS = ("metric", "simulation", "signal", "difference", "note")


def compare_metrics(simulation: dict, measured: dict) -> list[dict]:
    """One row per metric: the simulation's value, the measured signal's, their difference (signal minus
    simulation), and why a value is missing."""
    rows = []
    for key in METRIC_KEYS:
        a, b = simulation.get(key), measured.get(key)
        notes = [
            f"{who}: {d['reasons'][key]}"
            for who, d, v in (("simulation", simulation, a), ("signal", measured, b))
            if v is None and key in d.get("reasons", {})
        ]
        rows.append(
            {
                "metric": key,
                "simulation": a,
                "signal": b,
                "difference": (b - a) if (a is not None and b is not None) else None,
                "note": "; ".join(notes),
            }
        )
    return rows
