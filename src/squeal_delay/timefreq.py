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

Metrics (:func:`tf_metrics`; the definitions are also in docs/timefrequency.md)
------------------------------------------------------------------------------
With A(t) the smoothed Hilbert envelope and f(t) the Hilbert instantaneous frequency of the band-passed
signal (band f_c (1 +- 0.25), f_c the median spectrogram ridge over the frames within 6 dB of the loudest):

* noise floor eta: the 10th percentile of A; a sample is *active* when A > 10 eta.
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

import numpy as np

__all__ = [
    "METRIC_KEYS",
    "fit_damped_sinusoid",
    "psd_peak_frequency",
    "Spectrogram",
    "MAX_SPECTROGRAM_VALUES",
    "spectrogram_values",
    "check_spectrogram_size",
    "spectrogram",
    "ridge",
    "bandpass",
    "hilbert_frequency",
    "zero_crossing_frequency",
    "TimeFrequencyView",
    "timefreq_view",
    "TFMetrics",
    "tf_metrics",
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
        raise ValueError("need at least 8 samples to fit a damped sinusoid")
    h = float(np.mean(np.diff(t)))
    if not np.allclose(np.diff(t), h, rtol=1e-6, atol=0):
        raise ValueError("the samples must be evenly spaced in time")
    scale = np.max(np.abs(x))
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError("the signal must be finite and not all zero")
    y = x / scale
    A = np.column_stack([y[1:-1], y[:-2]])
    (c1, c2), *_ = np.linalg.lstsq(A, y[2:], rcond=None)
    if not c2 < 0:
        raise ValueError("the record is not a damped or growing oscillation")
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


def check_spectrogram_size(samples: int, sampling_rate_hz: float, window_s: float, hop_s: float) -> None:
    """Refuse a spectrogram past :data:`MAX_SPECTROGRAM_VALUES`, saying which hop would do."""
    n = window_s * sampling_rate_hz
    if n < 8:
        raise ValueError(
            f"a {window_s:g} s window holds {n:.3g} samples at {sampling_rate_hz:g} Hz (at least 8 are needed): is "
            "the sampling rate right (a time column in ms rather than s gives a rate 1000 times too low)?"
        )
    if n > samples:
        raise ValueError(f"the {window_s:g} s window is longer than the signal ({samples / sampling_rate_hz:g} s)")
    size = spectrogram_values(samples, sampling_rate_hz, window_s, hop_s)
    if not size <= MAX_SPECTROGRAM_VALUES:
        bins = 4 * window_s * sampling_rate_hz / 2 + 1
        frames = MAX_SPECTROGRAM_VALUES / bins - 1
        advice = f"a hop of at least {samples / frames / sampling_rate_hz:.3g} s" if frames >= 1 else "a shorter window"
        raise ValueError(
            f"a spectrogram with a {window_s:g} s window every {hop_s:g} s of this {samples / sampling_rate_hz:g} s "
            f"signal would hold {size:.3g} values ({size * 8 / 1e9:.3g} GB; at most {MAX_SPECTROGRAM_VALUES:g}): use "
            f"{advice}"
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
        raise ValueError(f"the window ({window_s} s = {n} samples) must be between 8 samples and the signal length")
    sft = signal.ShortTimeFFT(
        signal.windows.hann(n, sym=False), hop=hop, fs=sampling_rate_hz, mfft=zero_pad * n, scale_to="psd"
    )
    power = sft.spectrogram(x)
    first, last = sft.lower_border_end[1], sft.upper_border_begin(len(x))[1]
    t = sft.t(len(x))[first:last]
    return Spectrogram(t, sft.f, power[:, first:last])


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


# --- instantaneous frequency -------------------------------------------------------------------------------


def bandpass(x, sampling_rate_hz: float, f_lo_hz: float, f_hi_hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth band-pass (second-order sections, forward and backward).

    The ends are padded by odd extension over 20 ms (or the whole signal if shorter), which continues an
    oscillation smoothly and keeps the filter's start-up transient off the ends of the record.
    """
    from scipy import signal

    x = np.asarray(x, dtype=float)
    sos = signal.butter(order, [f_lo_hz, f_hi_hz], btype="bandpass", fs=sampling_rate_hz, output="sos")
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


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index pairs of the True runs of ``mask`` (stop exclusive)."""
    padded = np.concatenate([[False], mask, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2], edges[1::2]))


def _close_gaps(mask: np.ndarray, max_gap: int) -> np.ndarray:
    out = mask.copy()
    runs = _runs(mask)
    for (_, stop), (start, _) in zip(runs[:-1], runs[1:]):
        if start - stop <= max_gap:
            out[stop:start] = True
    return out


def _power_of_two_scale(x: np.ndarray) -> float:
    """1, or for a signal whose peak lies outside 1e-100..1e100 the power of two that brings it near 1: squared
    in a spectrogram such a signal would overflow or underflow. A power of two scales every result exactly."""
    peak = float(np.max(np.abs(x))) if len(x) else 0.0
    if peak == 0.0 or 1e-100 <= peak <= 1e100:
        return 1.0
    return 2.0 ** round(math.log2(peak))


def tf_metrics(
    x, sampling_rate_hz: float, window_s: float = 0.05, hop_s: float = 0.005, band_rel: float = 0.25
) -> TFMetrics:
    """The time-frequency metrics of a squeal burst (module docstring); ``x`` sampled at ``sampling_rate_hz``."""
    from scipy import signal
    from scipy.ndimage import uniform_filter1d

    x = np.asarray(x, dtype=float)
    scale = _power_of_two_scale(x)
    if scale != 1.0:
        m = tf_metrics(x / scale, sampling_rate_hz, window_s, hop_s, band_rel)
        for key in ("noise_floor", "bounded_level", "baseline"):
            if key in m.details:
                m.details[key] *= scale
        return m
    fs = float(sampling_rate_hz)
    values: dict = {}
    reasons: dict = {}
    spec = spectrogram(x, fs, window_s, hop_s)
    f_ridge, p_ridge = ridge(spec, 20.0, 0.45 * fs)
    loud = p_ridge >= 0.25 * np.max(p_ridge)
    f_c = float(np.median(f_ridge[loud]))
    band = bandpass(x, fs, f_c * (1 - band_rel), f_c * (1 + band_rel))
    analytic = signal.hilbert(band)
    env = np.abs(analytic)
    phase = np.unwrap(np.angle(analytic))
    cycles = max(int(round(2.0 * fs / f_c)), 1)
    env = uniform_filter1d(env, cycles, mode="nearest")
    edge = int(round(0.005 * fs))  # filter and transform edge effects
    env[:edge] = env[-edge:] = np.nan
    t = np.arange(len(x)) / fs

    def window_freq(sl: slice) -> float:
        return float(np.polyfit(t[sl], phase[sl], 1)[0] / (2.0 * np.pi))

    eta = float(np.nanquantile(env, 0.10))
    a_max = float(np.nanmax(env))
    a_b = float(np.nanmedian(env[env >= 0.7 * a_max]))
    min_len = int(round(0.005 * fs))
    details = {"center_freq_hz": f_c, "noise_floor": eta, "bounded_level": a_b}

    if a_b < 30.0 * eta:
        for k in METRIC_KEYS:
            reasons[k] = "no burst: the loudest level is less than 30 times the noise floor"
        return TFMetrics(values, reasons, details)

    plateau_runs = _runs(_close_gaps(np.nan_to_num(env) >= 0.8 * a_b, min_len))
    p0, p1 = max(plateau_runs, key=lambda r: r[1] - r[0])
    details["plateau_s"] = [float(t[p0]), float(t[p1 - 1])]
    tenth = max((p1 - p0) // 10, 1)
    change = float(np.nanmean(env[p1 - tenth : p1]) / np.nanmean(env[p0 : p0 + tenth]))
    if not (1 / 1.15 <= change <= 1.15):
        why = "no plateau: at its loudest the level is still " + ("rising" if change > 1 else "falling")
        for k in ("f_bounded_hz", "drop_rel", "t_bounded_s", "asymmetry", "f_fade_hz"):
            reasons[k] = why
        values["f_grow_hz"] = window_freq(slice(p0, p1))
        return TFMetrics(values, reasons, details)
    mid = slice(p0 + (p1 - p0) // 10, p1 - (p1 - p0) // 10)
    values["f_bounded_hz"] = window_freq(mid)

    lo, hi = max(10.0 * eta, 0.05 * a_b), 0.5 * a_b
    rising = [r for r in _runs((env >= lo) & (env <= hi)) if r[1] <= p0 and r[1] - r[0] >= min_len]
    grow = rising[-1] if rising else None
    if grow is not None:
        g = slice(*grow)
        slope, intercept = np.polyfit(t[g], np.log(env[g]), 1)
        if slope > 0:
            values["t_bounded_s"] = float((math.log(a_b) - intercept) / slope)
            values["f_grow_hz"] = window_freq(g)
            details["growth_rate_1_s"] = float(slope)
            details["growth_window_s"] = [float(t[g.start]), float(t[g.stop - 1])]
        else:
            grow = None
    if grow is None:
        reasons["f_grow_hz"] = reasons["t_bounded_s"] = reasons["drop_rel"] = (
            "no growth: no stretch of at least 5 ms rising to half the bounded level from above the noise"
        )
    else:
        values["drop_rel"] = (values["f_grow_hz"] - values["f_bounded_hz"]) / values["f_grow_hz"]

    fade_lo = max(10.0 * eta, 0.1 * a_b)
    falling = [r for r in _runs((env >= fade_lo) & (env <= hi)) if r[0] >= p1 and r[1] - r[0] >= min_len]
    if falling:
        fwin = slice(*falling[0])
        values["f_fade_hz"] = window_freq(fwin)
        details["fade_window_s"] = [float(t[fwin.start]), float(t[fwin.stop - 1])]
    else:
        reasons["f_fade_hz"] = "no fade: after the plateau the level does not spend 5 ms between 0.5x and 0.1x of it"

    quiet = np.nan_to_num(env, nan=np.inf) < max(3.0 * eta, 0.01 * a_b)
    baseline = float(np.median(x[quiet])) if quiet.any() else float(np.median(x))
    sos = signal.butter(4, min(3.5 * f_c, 0.45 * fs), btype="lowpass", fs=fs, output="sos")
    smooth = signal.sosfiltfilt(sos, x) - baseline
    k = np.nonzero((band[:-1] < 0) & (band[1:] >= 0))[0]
    k = k[(k >= mid.start) & (k < mid.stop)]
    if len(k) >= 3:
        tops = [smooth[a:b].max() for a, b in zip(k[:-1], k[1:])]
        bottoms = [-smooth[a:b].min() for a, b in zip(k[:-1], k[1:])]
        values["asymmetry"] = float(np.median(tops) / np.median(bottoms))
    else:
        reasons["asymmetry"] = "the plateau holds fewer than three cycles"
    details["baseline"] = baseline
    return TFMetrics(values, reasons, details)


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
