"""Frequency and growth of signals (paper Sec. 5; Sec. 4.1 for the fitted growth of a linear run).

This module will hold the time-frequency analysis of Sec. 5; for now it has the estimators the
simulation checks need: a damped-sinusoid fit and the frequency of the power spectral density peak.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

__all__ = ["fit_damped_sinusoid", "psd_peak_frequency"]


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
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(x, dtype=float)
    fs = 1.0 / float(np.mean(np.diff(t)))
    nfft = int(2 ** math.ceil(math.log2(max(len(x), fs / resolution_hz))))
    f, p = signal.periodogram(x - x.mean(), fs=fs, window="hann", nfft=nfft, detrend=False)
    lo = max(int(np.searchsorted(f, min_hz)), 1)
    k = int(np.argmax(p[lo:-1])) + lo
    a, b, c = np.log(p[k - 1 : k + 2] + 1e-300)
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    return float(f[k] + shift * (f[1] - f[0]))
