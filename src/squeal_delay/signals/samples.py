"""What every signal reader shares: the limits, one channel's samples and rate (:class:`Recording`), the checks of
size and finiteness, time units, the choice of a channel, and uniform sampling checked to the stamps' resolution.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import SignalError

__all__ = ["TIME_UNITS", "Recording", "time_unit_of"]


#: Time units and their length in seconds.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


#: The most samples a signal may hold (a float64 copy is 240 MB; 10 min at 51.2 kHz). Longer records are
#: refused before they are read, so memory stays bounded whatever the file declares.
MAX_SIGNAL_SAMPLES = 30_000_000


#: The largest text file read (CSV, TSV, UFF: parsing text costs several times its size in memory).
MAX_TEXT_BYTES = 512 * 2**20


#: The column the pipeline and ``squeal-delay simulate`` write the acceleration to: the default channel.
ACCELERATION_COLUMN = "a_m_s2"


_TIME_NAME = re.compile(r"^\s*(t|time|zeit|temps|tiempo|timestamp)(\b|_|\s|\[|\()", re.IGNORECASE)


_UNIT_IN_NAME = re.compile(r"(?:\[\s*|\(\s*|_|\s)(s|sec|ms|msec|us|µs|μs|usec|ns)\s*[\])]?\s*$", re.IGNORECASE)


_UNIT_ALIASES = {"s": "s", "sec": "s", "ms": "ms", "msec": "ms", "us": "us", "µs": "us", "μs": "us", "usec": "us"}


_UNIT_ALIASES["ns"] = "ns"


@dataclass(frozen=True)
class Recording:
    """One channel of a file: samples, the rate it gives (None if it gives none), and the channel's name."""

    values: np.ndarray
    sampling_rate_hz: float | None
    channel: str


def _error(path, problem: str, option: str | None = None):
    raise SignalError(f"{path}: {problem}", option)


def _check_samples(path, count: int, what: str = "the signal") -> None:
    if count > MAX_SIGNAL_SAMPLES:
        _error(
            path,
            f"{what} holds {count:.4g} samples, more than the {MAX_SIGNAL_SAMPLES:.3g} allowed "
            f"({8 * count / 1e9:.3g} GB as float64): cut the record to the event to analyse",
        )


def _check_text_size(path: Path) -> None:
    size = path.stat().st_size
    if size > MAX_TEXT_BYTES:
        _error(
            path,
            f"a {size / 2**20:.0f} MB text file is more than the {MAX_TEXT_BYTES >> 20} MB read as text: save the "
            "record as WAV, FLAC, TDMS, MDF4, NPY or Parquet",
        )


def time_unit_of(name: str) -> str | None:
    """The time unit a column name states (``Time [ms]``, ``t_ms``, ``time_us``, ``Zeit (s)``), or None."""
    match = _UNIT_IN_NAME.search(name)
    return _UNIT_ALIASES.get(match.group(1).lower().replace("μ", "µ")) if match else None


def _is_time_name(name: str) -> bool:
    return bool(_TIME_NAME.match(name)) and (time_unit_of(name) is not None or name.strip().lower() in _BARE_TIME)


_BARE_TIME = {"t", "time", "zeit", "temps", "tiempo", "timestamp"}


def _choose(path, names: list[str], channel, what: str = "column", skip=()) -> str:
    """The channel ``channel`` among ``names`` (a name), else the acceleration column or the first not in ``skip``."""
    if channel is not None:
        if channel not in names:
            _error(path, f"no {what} {channel!r}; the {what}s are {', '.join(map(repr, names))}", "--channel")
        if channel in skip:
            _error(path, f"{channel!r} is the time {what}: name the {what} of values to analyse", "--channel")
        return channel
    others = [n for n in names if n not in skip]
    if not others:
        _error(path, f"needs a time {what} and a {what} of values; it has only {', '.join(map(repr, names))}")
    return ACCELERATION_COLUMN if ACCELERATION_COLUMN in others else others[0]


def _uniform_rate(path, t: np.ndarray, name: str, resolution_s: float, given_hz: float | None) -> float:
    """The sampling rate of the time stamps ``t`` (s), checked uniform to their written ``resolution_s``.

    A stamp rounded to r is off its sample's true time by at most r / 2, so the stamps may stray from the
    straight line through the first and last by up to r (plus 1% of a step for a clock's jitter); a missing
    sample moves every later stamp by a whole step. Stamps too coarse to tell one sample from the next need
    ``given_hz``; a given rate that disagrees with the stamps is an error naming both.
    """
    n = len(t)
    if n < 2:
        return given_hz
    steps = np.diff(t)
    coarse_stamps = t[-1] > t[0] and resolution_s >= 0.45 * (t[-1] - t[0]) / (n - 1)
    if not np.all(steps >= 0 if coarse_stamps else steps > 0):  # coarse stamps may repeat, never go back
        row = int(np.argmax(~(steps >= 0 if coarse_stamps else steps > 0))) + 2
        _error(
            path,
            f"the time column {name!r} does not increase at row {row} ({float(t[row - 2])!r} then "
            f"{float(t[row - 1])!r})",
        )
    span = float(t[-1] - t[0])
    dt = span / (n - 1)
    exact = 0.01 * dt + 8 * float(np.spacing(np.max(np.abs(t))))
    off = np.abs(t - (t[0] + dt * np.arange(n)))
    worst = float(off.max())
    coarse = resolution_s >= 0.45 * dt
    if worst > exact + resolution_s:  # more than rounding to the written resolution explains
        tol_step = 2 * resolution_s + 2 * exact
        bad = np.flatnonzero(np.abs(steps - np.median(steps)) > tol_step)
        where = (
            f"a step of {float(steps[bad[0]]):.6g} s at row {int(bad[0]) + 2} where the others are "
            f"{float(np.median(steps)):.6g} s"
            if len(bad)
            else f"the stamps drift from a uniform clock by up to {worst:.3g} s"
        )
        _error(
            path,
            f"the time column {name!r} is unevenly spaced ({where}; the stamps are written to {resolution_s:.3g} s)",
        )
    if worst > exact and coarse and given_hz is None:  # rounded stamps that cannot tell one sample from the next
        _error(
            path,
            f"the time column {name!r} is written to {resolution_s:.3g} s, too coarse for its sampling step of "
            f"{dt:.3g} s to show a missing sample: give the sampling rate",
            "--sampling-rate-hz",
        )
    from_stamps = (n - 1) / span
    if given_hz is not None:
        # the stamps fix the span to within 2 r, so the rate to within 2 r / span
        tolerance = max(1e-3, 2 * resolution_s / span + 1e-6)
        if abs(given_hz - from_stamps) > tolerance * from_stamps:
            _error(
                path,
                f"the sampling rate given, {given_hz:g} Hz, disagrees with the time column {name!r}, which gives "
                f"{from_stamps:.6g} Hz: give the rate or the time column, not both",
                "--sampling-rate-hz",
            )
        return given_hz
    return from_stamps
