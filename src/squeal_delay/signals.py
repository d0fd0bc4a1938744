"""Measured signals (paper Sec. 5): reading and validating a user's file, and closed-form squeal bursts.

Reading: :func:`read_signal` takes CSV (a time column and a value column), WAV, or NPY (with a sampling
rate), and rejects a bad file with a :class:`SignalError` naming the file and the problem.

Synthesis: :func:`burst_signal` makes an amplitude- and frequency-modulated burst from a closed-form
description (:class:`BurstSpec`) with its true envelope and instantaneous frequency. It shares nothing
with the delay model; the estimators of :mod:`squeal_delay.timefreq` are tested on it, and the bundled
stand-in for the paper's measured signal (data/test_signal/) is made by it.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

__all__ = ["MAX_SIGNAL_SAMPLES", "SignalError", "Signal", "read_signal", "BurstSpec", "burst_signal"]


class SignalError(ValueError):
    """A signal file that cannot be analysed; the message names the file and the problem."""


@dataclass(frozen=True)
class Signal:
    """Samples ``values`` at ``sampling_rate_hz`` (uniform), from ``path``."""

    values: np.ndarray
    sampling_rate_hz: float
    path: str

    @property
    def t_s(self) -> np.ndarray:
        return np.arange(len(self.values)) / self.sampling_rate_hz

    @property
    def duration_s(self) -> float:
        return len(self.values) / self.sampling_rate_hz


#: The most samples a signal may hold (a float64 copy is 240 MB; 10 min at 51.2 kHz). Longer records are
#: refused before they are read, so memory stays bounded whatever the file declares.
MAX_SIGNAL_SAMPLES = 30_000_000

#: The largest CSV read (text costs about 40 bytes a row, and parsing it several times that in memory).
MAX_CSV_BYTES = 512 * 2**20


def _fail(path, problem: str):
    raise SignalError(f"{path}: {problem}")


def _check_path(path: Path) -> None:
    """A path that names an existing, non-empty regular file; else a message that says what it names."""
    from squeal_delay.io import input_file_problem

    problem = input_file_problem(path)
    if problem is not None:
        _fail(path, problem)


def _check_samples(path, count: int, what: str = "the signal") -> None:
    if count > MAX_SIGNAL_SAMPLES:
        _fail(
            path,
            f"{what} holds {count:.4g} samples, more than the {MAX_SIGNAL_SAMPLES:.3g} allowed "
            f"({8 * count / 1e9:.3g} GB as float64): cut the record to the event to analyse",
        )


def read_signal(
    path,
    sampling_rate_hz: float | None = None,
    column: str | None = None,
    time_column: str = "t_s",
    min_duration_s: float = 0.0,
) -> Signal:
    """Read a signal from CSV, WAV, NPY or Parquet and check it.

    CSV and Parquet: the time column (``time_column``, default ``t_s``, else the first column) must increase
    evenly, and gives the sampling rate unless ``sampling_rate_hz`` is given; the value column is ``column``
    or the first column that is not time. WAV: the rate is the file's; the first channel, or ``column`` as a
    channel number. NPY: a 1-D array; ``sampling_rate_hz`` is required.
    Every value must be finite, the signal at least ``min_duration_s`` long and at most
    :data:`MAX_SIGNAL_SAMPLES` samples.
    """
    if str(path).strip() == "":
        raise SignalError("the signal path is empty: give a signal file")
    path = Path(path)
    _check_path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        values, rate = _read_csv(path, sampling_rate_hz, column, time_column)
    elif suffix == ".wav":
        values, rate = _read_wav(path, sampling_rate_hz, column)
    elif suffix == ".npy":
        values, rate = _read_npy(path, sampling_rate_hz)
    elif suffix == ".parquet":
        values, rate = _read_parquet(path, sampling_rate_hz, column, time_column)
    else:
        _fail(path, f"unknown file type {suffix!r}; use .csv, .wav, .npy or .parquet")
    if len(values) < 2:
        _fail(path, "fewer than two samples")
    bad = ~np.isfinite(values)
    if bad.any():
        _fail(path, f"{int(bad.sum())} value(s) are NaN or infinite (the first at sample {int(np.argmax(bad))})")
    if np.all(values == values[0]):
        _fail(path, f"every sample is {float(values[0]):g}: a constant signal has no vibration to analyse")
    if not (rate is not None and math.isfinite(rate) and rate > 0):
        _fail(path, "no valid sampling rate (give one, > 0 Hz)")
    duration = len(values) / rate
    if duration < min_duration_s:
        _fail(path, f"{duration:.6g} s long, shorter than one analysis window ({min_duration_s:g} s)")
    return Signal(values.astype(float), float(rate), str(path))


def _pick_columns(path, names: list[str], column, time_column) -> tuple[str, str]:
    """The time and value column of a table: ``time_column`` (else the first), and ``column`` (else the next)."""
    seen = set()
    for name in names:
        if name in seen:
            _fail(path, f"the column name {name!r} appears twice in the header: give each column its own name")
        seen.add(name)
    tcol = time_column if time_column in names else names[0]
    if column is not None:
        if column not in names:
            _fail(path, f"no column {column!r}; the columns are {', '.join(map(str, names))}")
        if column == tcol:
            _fail(path, f"{column!r} is the time column: name the column of values to analyse")
        return tcol, column
    others = [c for c in names if c != tcol]
    if not others:
        _fail(path, "needs a time column and a value column")
    return tcol, others[0]


def _numbers(path, raw, name: str, line_offset: int) -> np.ndarray:
    """Column ``raw`` (text cells, a pandas Series) as finite floats, or a message naming the first bad cell."""
    import pandas as pd

    values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    missing = raw.isna().to_numpy()
    spelled_nan = raw.str.strip().str.lower().isin(["nan", "+nan", "-nan"]).to_numpy()
    text = np.isnan(values) & ~missing & ~spelled_nan
    if missing.any() or text.any():
        first = int(np.argmax(missing | text))
        shown = "an empty cell" if missing[first] else f"{str(raw.iloc[first])[:40]!r}"
        _fail(path, f"column {name!r} holds {shown} at row {first + 1} (line {first + line_offset}), not a number")
    bad = ~np.isfinite(values)
    if bad.any():
        first = int(np.argmax(bad))
        _fail(
            path,
            f"{int(bad.sum())} value(s) in column {name!r} are NaN or infinite (the first, {float(values[first])!r}, "
            f"at row {first + 1}, line {first + line_offset})",
        )
    return values


def _time_rate(path, t: np.ndarray, tcol: str, rate):
    """Check a time column (increasing, even) and return the sampling rate it gives (unless ``rate`` is given)."""
    dt = np.diff(t)
    if len(dt) and not np.all(dt > 0):
        row = int(np.argmax(~(dt > 0))) + 2
        _fail(
            path,
            f"the time column {tcol!r} does not increase at row {row} "
            f"({float(t[row - 2])!r} then {float(t[row - 1])!r})",
        )
    # even to 1e-3 of a step, allowing the rounding of the time stamps themselves (absolute clock times of 1e9 s
    # are stored to 2.4e-7 s)
    if len(dt) and not np.allclose(dt, dt.mean(), rtol=1e-3, atol=4 * float(np.spacing(np.max(np.abs(t))))):
        _fail(path, f"the time column {tcol!r} is unevenly spaced (steps from {dt.min():.6g} to {dt.max():.6g} s)")
    if rate is None and len(dt):
        rate = (len(t) - 1) / float(t[-1] - t[0])
    return rate


def _read_csv(path, rate, column, time_column):
    import csv
    import io

    import pandas as pd

    size = path.stat().st_size
    if size > MAX_CSV_BYTES:
        _fail(
            path,
            f"a {size / 2**20:.0f} MB CSV file is more than the {MAX_CSV_BYTES >> 20} MB read as text: "
            "save the record as WAV, NPY or Parquet",
        )
    from squeal_delay.io import decode_utf8

    text, problem = decode_utf8(path.read_bytes())
    if problem is not None:
        _fail(path, problem)
    try:
        header = [name.strip() for name in next(csv.reader(io.StringIO(text), skipinitialspace=True), [])]
    except csv.Error as err:
        _fail(path, f"not readable as CSV ({err})")
    if not header:
        _fail(path, "no header line")
    if len(header) == 1:
        for name, sep in (("semicolons", ";"), ("tabs", "\t"), ("spaces", " ")):
            if sep in header[0]:
                _fail(
                    path,
                    f"the header is separated by {name}; a CSV file here is comma-separated, with a decimal point "
                    "(save it so, or as WAV, NPY or Parquet)",
                )
    tcol, vcol = _pick_columns(path, header, column, time_column)
    try:  # names as stripped above: a header written "t_s, v" names the columns t_s and v
        frame = pd.read_csv(
            io.StringIO(text),
            header=0,
            names=header,
            usecols=[tcol, vcol],
            dtype=str,
            keep_default_na=False,
            na_values=[""],
            skipinitialspace=True,
        )
    except (pd.errors.EmptyDataError, pd.errors.ParserError, ValueError) as err:
        _fail(path, f"not readable as CSV ({str(err).strip().splitlines()[-1][:200]})")
    if frame.empty:
        _fail(path, "no data rows")
    _check_samples(path, len(frame))
    t = _numbers(path, frame[tcol], tcol, 2)
    values = _numbers(path, frame[vcol], vcol, 2)
    return values, _time_rate(path, t, tcol, rate)


def _read_parquet(path, rate, column, time_column):
    """A table (e.g. a simulation written by the pipeline or the CLI: t_s and value columns)."""
    import pyarrow.parquet as pq

    try:
        handle = pq.ParquetFile(path)
        names = list(handle.schema_arrow.names)
        rows = handle.metadata.num_rows
    except Exception as err:  # pyarrow raises several kinds for a damaged file
        _fail(path, f"not a readable Parquet file ({err.__class__.__name__})")
    if not names:
        _fail(path, "the table has no columns")
    _check_samples(path, rows)
    tcol, vcol = _pick_columns(path, names, column, time_column)
    try:
        table = handle.read(columns=[tcol, vcol])
        t = table.column(tcol).to_numpy()
        raw = table.column(vcol).to_numpy()
    except Exception as err:
        _fail(path, f"not a readable Parquet file ({err.__class__.__name__})")
    for name, data in ((tcol, t), (vcol, raw)):
        if not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
            kind = "text or other objects" if data.dtype == object else f"{data.dtype} values"
            _fail(path, f"column {name!r} holds {kind}, not numbers")
    t = np.asarray(t, dtype=float)
    bad = ~np.isfinite(t)
    if bad.any():
        _fail(path, f"the time column {tcol!r} is not finite at row {int(np.argmax(bad)) + 1}")
    return np.asarray(raw, dtype=float), _time_rate(path, t, tcol, rate)


def _read_wav(path, rate, column):
    import warnings

    from scipy.io import wavfile

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", wavfile.WavFileWarning)
        try:
            try:  # mapped first: the sample count is known before anything is copied
                file_rate, data = wavfile.read(path, mmap=True)
            except ValueError:  # 24-bit and some other layouts cannot be mapped
                _check_samples(path, path.stat().st_size // 2, "the file")
                file_rate, data = wavfile.read(path)
        except SignalError:
            raise
        except Exception as err:  # scipy raises ValueError, EOFError, even UnboundLocalError for a mangled header
            _fail(path, f"not a readable WAV file ({err.__class__.__name__}: {err})")
    for w in caught:
        text = str(w.message)
        if "EOF" in text or "ncomplete" in text or "truncat" in text.lower():
            _fail(path, f"the WAV file is truncated ({text}): its data chunk ends early")
    _check_samples(path, data.shape[0])
    if column is not None and not str(column).isdigit():
        _fail(path, f"a WAV file has channels, not named columns: give a channel number from 0, got {column!r}")
    channels = data.shape[1] if data.ndim == 2 else 1
    channel = int(column) if column is not None else 0
    if channel >= channels:
        _fail(path, f"no channel {channel}; the file has {channels} (numbered from 0)")
    if data.ndim == 2:
        data = data[:, channel]
    data = np.array(data)  # a copy of one channel, off the mapped file
    if data.dtype == np.uint8:  # 8-bit WAV is unsigned, silence at 128
        data = (data.astype(float) - 128.0) / 128.0
    elif np.issubdtype(data.dtype, np.integer):
        data = data / float(np.iinfo(data.dtype).max)
    return data.astype(float), float(rate or file_rate)


def _read_npy(path, rate):
    with open(path, "rb") as handle:  # the header first: its shape must fit the file and the limit
        try:
            version = np.lib.format.read_magic(handle)
            if version == (1, 0):
                shape, _, dtype = np.lib.format.read_array_header_1_0(handle)
            else:
                shape, _, dtype = np.lib.format.read_array_header_2_0(handle)
        except ValueError as err:
            _fail(path, f"not a readable NPY file ({err})")
        offset = handle.tell()
    if len(shape) != 1:
        _fail(path, f"expected a 1-D array, found shape {shape}")
    if dtype.hasobject:
        _fail(path, f"the array holds {dtype} values, not numbers")
    _check_samples(path, shape[0])
    needed = shape[0] * dtype.itemsize
    held = path.stat().st_size - offset
    if held < needed:
        _fail(path, f"the file is truncated: its header declares {shape[0]} samples ({needed} bytes), it holds {held}")
    try:
        data = np.load(path, allow_pickle=False)
    except ValueError as err:
        _fail(path, f"not a readable NPY file ({err})")
    if np.iscomplexobj(data):
        _fail(path, "the array is complex: give the real signal (its imaginary part would be lost)")
    if not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
        _fail(path, f"the array holds {data.dtype} values, not numbers")
    if rate is None:
        _fail(path, "an NPY file carries no sampling rate: give one")
    return data.astype(float), rate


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
        """The metrics this burst has by construction (as :func:`squeal_delay.timefreq.tf_metrics` defines them,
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
        raise ValueError("harmonic must be < 0.25 (the peaks are then exactly 1 +- harmonic)")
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
