"""Measured signals (paper Sec. 5): reading and validating a user's file, and closed-form squeal bursts.

Reading: :func:`read_signal` takes one channel of a measurement file (CSV, TSV, Parquet, WAV, FLAC, NI TDMS,
ASAM MDF4, UFF type 58 or NPY; the readers are in :mod:`squeal_delay.signals.readers`) and rejects a bad file with a
:class:`SignalError` naming the file and the problem.

Synthesis: :func:`burst_signal` makes an amplitude- and frequency-modulated burst from a closed-form
description (:class:`BurstSpec`) with its true envelope and instantaneous frequency. It shares nothing
with the delay model; the estimators of :mod:`squeal_delay.signals.timefreq` are tested on it, and the bundled
stand-in for the paper's measured signal (data/test_signal/) is made by it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import InputError, SignalError
from squeal_delay.io import input_file_problem
from squeal_delay.signals.readers import read_recording
from squeal_delay.signals.samples import MAX_SIGNAL_SAMPLES

__all__ = [
    "MAX_SIGNAL_SAMPLES",
    "Signal",
    "read_signal",
    "BurstSpec",
    "burst_signal",
    "EventSpec",
    "RecordSpec",
    "record_signal",
    "random_record",
]


@dataclass(frozen=True)
class Signal:
    """Samples ``values`` at ``sampling_rate_hz`` (uniform), from ``channel`` of ``path``, in the ``unit`` the file
    names for the channel (None where it names none)."""

    values: np.ndarray
    sampling_rate_hz: float
    path: str
    channel: str = ""
    unit: str | None = None

    @property
    def t_s(self) -> np.ndarray:
        return np.arange(len(self.values)) / self.sampling_rate_hz

    @property
    def duration_s(self) -> float:
        return len(self.values) / self.sampling_rate_hz


def _fail(path, problem: str):
    raise SignalError(f"{path}: {problem}")


def read_signal(
    path,
    sampling_rate_hz: float | None = None,
    channel: str | None = None,
    time_column: str | None = None,
    min_duration_s: float = 0.0,
    time_unit: str | None = None,
) -> Signal:
    """Read one channel of a measurement file and check it (formats and channels: :mod:`squeal_delay.signals.readers`).

    Every value must be finite, the signal not constant, at least ``min_duration_s`` long and at most
    :data:`MAX_SIGNAL_SAMPLES` samples. ``path`` must be a regular file (a folder or a device is refused before
    anything is read, so reading cannot hang).
    """

    if str(path).strip() == "":
        raise SignalError("the signal path is empty: give a signal file")
    path = Path(path)
    problem = input_file_problem(path)
    if problem is not None:
        _fail(path, problem)
    rec = read_recording(path, sampling_rate_hz, channel, time_unit, time_column)
    values, rate = rec.values, rec.sampling_rate_hz
    where = f"{path} ({rec.channel})" if rec.channel else str(path)
    if len(values) < 2:
        _fail(where, "fewer than two samples")
    bad = ~np.isfinite(values)
    if bad.any():
        _fail(where, f"{int(bad.sum())} value(s) are NaN or infinite (the first at sample {int(np.argmax(bad))})")
    if np.all(values == values[0]):
        _fail(where, f"every sample is {float(values[0]):g}: a constant signal has no vibration to analyse")
    if not (rate is not None and math.isfinite(rate) and rate > 0):
        _fail(where, "no valid sampling rate (give one, > 0 Hz)")
    duration = len(values) / rate
    if duration < min_duration_s:
        _fail(where, f"{duration:.6g} s long, shorter than one analysis window ({min_duration_s:g} s)")
    return Signal(values.astype(float, copy=False), float(rate), str(path), rec.channel, rec.unit)


@dataclass(frozen=True)
class BurstSpec:
    """Closed-form description of a squeal burst (units: s, Hz, and the signal's unit, e.g. m/s^2).

    Envelope (of the fundamental): ``A_b exp(growth (t - t_bounded))`` before ``t_bounded``, ``A_b`` until
    ``t_fade``, then ``A_b exp(-decay (t - t_fade))``. Frequency: ``f_grow`` while growing, falling to
    ``f_bounded`` over ``drop_time_s`` (a tanh step centred at t_bounded), then while fading returning
    towards ``f_grow`` as ``f_bounded + (f_grow - f_bounded) (1 - A / A_b)``. Waveform
    ``A (cos phi + harmonic cos 2 phi) + offset + noise``: positive and negative peaks are
    ``1 + harmonic`` and ``1 - harmonic`` times A. Noise: white Gaussian, its standard deviation set by
    ``snr_db`` against the bounded fundamental's RMS ``A_b / sqrt 2``, scaled over time by
    ``noise_shape`` (a reciprocating rig's sliding speed, see :func:`burst_signal`).
    """

    sampling_rate_hz: float = 25600.0
    duration_s: float = 1.0
    t_bounded_s: float = 0.35
    t_fade_s: float = 0.65
    growth_1_s: float = 60.0
    decay_1_s: float = 25.0
    f_grow_hz: float = 1730.0
    f_bounded_hz: float = 1690.0
    drop_time_s: float = 0.002
    amplitude: float = 20.0
    harmonic: float = 0.12
    offset: float = 0.05
    snr_db: float = 30.0
    reciprocating_hz: float = 0.0
    seed: int = 20080516

    def truth(self) -> dict:
        """The metrics this burst has by construction (as :func:`squeal_delay.signals.timefreq.tf_metrics` defines them,
        except f_fade, which depends on the window: see :func:`burst_signal`'s true frequency)."""
        return {
            "f_grow_hz": self.f_grow_hz,
            "f_bounded_hz": self.f_bounded_hz,
            "drop_rel": (self.f_grow_hz - self.f_bounded_hz) / self.f_grow_hz,
            "t_bounded_s": self.t_bounded_s,
            "asymmetry": (1 + self.harmonic) / (1 - self.harmonic),
        }

    def as_dict(self) -> dict:
        return asdict(self)


def burst_signal(spec: BurstSpec) -> dict[str, np.ndarray]:
    """Samples of the burst: ``t_s``, ``value``, ``true_envelope``, ``true_freq_hz`` (see :class:`BurstSpec`).

    With ``reciprocating_hz`` > 0 the noise follows the sliding speed of a reciprocating rig,
    ``0.3 + 0.7 |cos(2 pi f_r t)|``; otherwise it is stationary. The noise is seeded (numpy PCG64).
    """
    if spec.harmonic >= 0.25:
        raise InputError("harmonic must be < 0.25 (the peaks are then exactly 1 +- harmonic)", parameter="harmonic")
    fs = spec.sampling_rate_hz
    t = np.arange(int(round(spec.duration_s * fs))) / fs
    a_b = spec.amplitude
    env = np.where(t < spec.t_bounded_s, a_b * np.exp(spec.growth_1_s * (t - spec.t_bounded_s)), a_b)
    env = np.where(t >= spec.t_fade_s, a_b * np.exp(-spec.decay_1_s * (t - spec.t_fade_s)), env)
    step = 0.5 * (1 + np.tanh((t - spec.t_bounded_s) / (0.5 * spec.drop_time_s)))
    freq = spec.f_grow_hz + (spec.f_bounded_hz - spec.f_grow_hz) * step
    fading = t >= spec.t_fade_s
    freq = np.where(fading, spec.f_bounded_hz + (spec.f_grow_hz - spec.f_bounded_hz) * (1 - env / a_b), freq)
    phase = 2 * np.pi * np.concatenate([[0.0], np.cumsum(0.5 * (freq[1:] + freq[:-1]) / fs)])
    clean = env * (np.cos(phase) + spec.harmonic * np.cos(2 * phase))
    rng = np.random.default_rng(spec.seed)
    sigma = (a_b / math.sqrt(2)) / 10 ** (spec.snr_db / 20)
    shape = 0.3 + 0.7 * np.abs(np.cos(2 * np.pi * spec.reciprocating_hz * t)) if spec.reciprocating_hz > 0 else 1.0
    value = clean + spec.offset + sigma * shape * rng.standard_normal(len(t))
    return {"t_s": t, "value": value, "true_envelope": env, "true_freq_hz": freq}


@dataclass(frozen=True)
class EventSpec:
    """One squeal event of a record, in closed form (s, Hz, the signal's unit), as :class:`BurstSpec` describes
    its envelope and frequency: growth to ``amplitude`` at ``t_bounded_s``, bounded until ``t_fade_s``, then a
    fade. ``t_bounded_s`` may lie before the record (already bounded at its start) and ``t_fade_s`` after it
    (still bounded at its end)."""

    t_bounded_s: float
    t_fade_s: float
    f_grow_hz: float
    f_bounded_hz: float
    amplitude: float = 20.0
    growth_1_s: float = 60.0
    decay_1_s: float = 25.0
    drop_time_s: float = 0.002

    def envelope(self, t: np.ndarray) -> np.ndarray:
        a = self.amplitude
        env = np.where(t < self.t_bounded_s, a * np.exp(np.minimum(self.growth_1_s * (t - self.t_bounded_s), 0)), a)
        return np.where(t >= self.t_fade_s, a * np.exp(-self.decay_1_s * (t - self.t_fade_s)), env)

    def frequency(self, t: np.ndarray) -> np.ndarray:
        step = 0.5 * (1 + np.tanh((t - self.t_bounded_s) / (0.5 * self.drop_time_s)))
        freq = self.f_grow_hz + (self.f_bounded_hz - self.f_grow_hz) * step
        fading = t >= self.t_fade_s
        return np.where(
            fading,
            self.f_bounded_hz + (self.f_grow_hz - self.f_bounded_hz) * (1 - self.envelope(t) / self.amplitude),
            freq,
        )

    def extent_s(self, duration_s: float, level: float = 0.1) -> tuple[float, float]:
        """Where the envelope is at least ``level`` times the amplitude, within [0, duration_s]."""
        start = self.t_bounded_s + math.log(level) / self.growth_1_s
        end = self.t_fade_s - math.log(level) / self.decay_1_s
        return max(start, 0.0), min(end, duration_s)


@dataclass(frozen=True)
class RecordSpec:
    """A record of several events (:class:`EventSpec`) in white noise of RMS ``noise_rms`` (seeded), with the
    harmonic and offset of :class:`BurstSpec`."""

    events: tuple
    sampling_rate_hz: float = 25600.0
    duration_s: float = 1.0
    noise_rms: float = 20.0 / math.sqrt(2) / 10**1.5  # 30 dB below a 20-unit squeal's RMS
    harmonic: float = 0.12
    offset: float = 0.05
    seed: int = 0


def record_signal(spec: RecordSpec) -> dict[str, np.ndarray]:
    """Samples of the record: ``t_s``, ``value``, and ``true_envelope`` and ``true_freq_hz`` of the loudest event
    at each time."""
    fs = spec.sampling_rate_hz
    t = np.arange(int(round(spec.duration_s * fs))) / fs
    clean = np.zeros(len(t))
    env_top = np.zeros(len(t))
    freq_top = np.full(len(t), np.nan)
    for e in spec.events:
        env = e.envelope(t)
        freq = e.frequency(t)
        phase = 2 * np.pi * np.concatenate([[0.0], np.cumsum(0.5 * (freq[1:] + freq[:-1]) / fs)])
        clean += env * (np.cos(phase) + spec.harmonic * np.cos(2 * phase))
        louder = env > env_top
        env_top = np.where(louder, env, env_top)
        freq_top = np.where(louder, freq, freq_top)
    rng = np.random.default_rng(spec.seed)
    value = clean + spec.offset + spec.noise_rms * rng.standard_normal(len(t))
    return {"t_s": t, "value": value, "true_envelope": env_top, "true_freq_hz": freq_top}


def random_record(seed: int, snr_db: float = 30.0) -> RecordSpec:
    """A seeded random record for the detector's tests: 0 to 3 events, some under way at the record's start or
    end, 0.5 to 3 s long, frequencies 800 Hz to 5 kHz (the second harmonic stays below 0.45 fs), amplitudes 5
    to 50, the noise ``snr_db`` below the RMS of the weakest event (of a 20-unit squeal if there is none)."""
    rng = np.random.default_rng([20081215, seed])
    duration = float(rng.uniform(0.5, 3.0))
    count = int(rng.integers(0, 4))
    events, t = [], float(rng.uniform(-0.3, 0.1))
    for _ in range(count):
        growth, decay = float(rng.uniform(40, 150)), float(rng.uniform(20, 80))
        t_b = t + float(rng.uniform(0.08, 0.2))
        t_f = t_b + float(rng.uniform(0.1, 0.6))
        f_g = float(rng.uniform(800, 5000))
        drop = float(rng.uniform(0.002, 0.03))
        events.append(EventSpec(t_b, t_f, f_g, f_g * (1 - drop), float(rng.uniform(5, 50)), growth, decay))
        t = t_f + math.log(10) / decay + float(rng.uniform(0.1, 0.4))  # the next starts after this one's extent
        if t > duration + 0.2:
            break
    kept = tuple(
        e
        for e in events
        if e.extent_s(duration)[1] - e.extent_s(duration)[0] > 0.05
        and e.t_bounded_s + math.log(0.1) / e.growth_1_s < duration - 0.05
    )
    weakest = min((e.amplitude for e in kept), default=20.0)
    return RecordSpec(kept, duration_s=duration, noise_rms=weakest / math.sqrt(2) / 10 ** (snr_db / 20), seed=seed)
