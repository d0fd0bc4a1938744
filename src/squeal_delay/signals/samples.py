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


#: The most samples a signal may hold: 1e7, 195 s at 51.2 kHz. Finding the squeal events of a record this long
#: peaks at 1.6 GB (measured: about 145 bytes a sample, for the band-passed, analytic and smoothed copies), so it
#: runs under a 2 GB address-space limit. Longer records are refused before they are read (from a file's header or
#: metadata where it has one), so memory stays bounded whatever the file declares.
MAX_SIGNAL_SAMPLES = 10_000_000


#: The largest CSV or TSV read: 10^7 rows of two columns are about 250 MB of text, read in chunks.
MAX_TEXT_BYTES = 512 * 2**20


#: The largest UFF read: pyuff parses the whole text at once, at about ten times its size (a 40 MB file of 2e6
#: samples peaks at 0.42 GB).
MAX_UFF_BYTES = 128 * 2**20


#: The column the pipeline and ``squeal-delay simulate`` write the acceleration to: the default channel.
ACCELERATION_COLUMN = "a_m_s2"


_TIME_NAME = re.compile(r"^\s*(t|time|zeit|temps|tiempo|timestamp)(\b|_|\s|\[|\()", re.IGNORECASE)


_UNIT_IN_NAME = re.compile(r"(?:\[\s*|\(\s*|_|\s)(s|sec|ms|msec|us|µs|μs|usec|ns)\s*[\])]?\s*$", re.IGNORECASE)


_UNIT_ALIASES = {"s": "s", "sec": "s", "ms": "ms", "msec": "ms", "us": "us", "µs": "us", "μs": "us", "usec": "us"}


_UNIT_ALIASES["ns"] = "ns"


@dataclass(frozen=True)
class Recording:
    """One channel of a file: samples, the rate it gives (None if it gives none), the channel's name, and the unit
    the file names for it (TDMS ``unit_string``, MDF4 channel units; None where the format has none)."""

    values: np.ndarray
    sampling_rate_hz: float | None
    channel: str
    unit: str | None = None


def _error(path, problem: str, option: str | None = None):
    raise SignalError(f"{path}: {problem}", option)


def _check_samples(path, count: int, what: str = "the signal") -> None:
    if count > MAX_SIGNAL_SAMPLES:
        _error(
            path,
            f"{what} holds {count:.4g} samples, more than the {MAX_SIGNAL_SAMPLES:.3g} allowed (its analysis needs "
            f"about 145 bytes a sample, {145 * count / 1e9:.3g} GB): cut the record into parts of at most "
            f"{MAX_SIGNAL_SAMPLES:.3g} samples (at 51.2 kHz, {MAX_SIGNAL_SAMPLES / 51200:.0f} s)",
        )


def _check_text_size(path: Path, limit: int = MAX_TEXT_BYTES) -> None:
    size = path.stat().st_size
    if size > limit:
        _error(
            path,
            f"a {size / 2**20:.0f} MB text file is more than the {limit >> 20} MB read as text: save the "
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


#: Stamps checked at a time.
_BLOCK = 2**20


def _uniform_rate(path, t: np.ndarray, name: str, resolution_s, given_hz: float | None) -> float:
    """The sampling rate of the time stamps ``t`` (s), checked uniform to their written ``resolution_s``.

    ``resolution_s`` is the step each stamp was written to (an array, one per stamp, or one number for all; 0 for
    stamps stored as binary numbers). A stamp rounded to r is off its sample's true time by at most r / 2, and the
    straight line through the first and last stamps is off by at most half the coarser of theirs, so stamp i may
    stray from that line by (r_i + max(r_first, r_last)) / 2 (plus 1% of a step for a clock's jitter). A writer of
    significant digits (``%.9g``) writes later stamps coarser than early ones, and each is judged by its own. A
    missing sample moves every later stamp by a whole step. Stamps too coarse to tell one sample from the next need
    ``given_hz``; a given rate that disagrees with the stamps is an error naming both.
    """
    n = len(t)
    if n < 2:
        return given_hz
    resolution_s = np.broadcast_to(np.asarray(resolution_s, dtype=float), (n,))
    typical = float(np.median(resolution_s[:: max(n // 100_000, 1)]))
    ends = max(float(resolution_s[0]), float(resolution_s[-1]))
    span = float(t[-1] - t[0])
    dt = span / (n - 1)
    coarse = span > 0 and typical >= 0.45 * dt  # stamps too coarse to tell one sample from the next
    exact = 0.01 * dt + 8 * float(np.spacing(max(abs(float(t[0])), abs(float(t[-1])))))
    worst, beyond = 0.0, None
    for start in range(0, n, _BLOCK):  # in blocks: a long record's memory is t and a block's temporaries
        stop = min(start + _BLOCK + 1, n)
        block = t[start:stop]
        steps = np.diff(block)
        rising = steps >= 0 if coarse else steps > 0  # coarse stamps may repeat, never go back
        if not np.all(rising):
            row = start + int(np.argmax(~rising)) + 2
            _error(
                path,
                f"the time column {name!r} does not increase at row {row} ({float(t[row - 2])!r} then "
                f"{float(t[row - 1])!r})",
            )
        off = np.arange(start, stop, dtype=float)  # |t - the line through the first and last stamps|
        off *= dt
        off += t[0]
        np.subtract(block, off, out=off)
        np.abs(off, out=off)
        worst = max(worst, float(off.max()))
        off -= 0.5 * resolution_s[start:stop]
        if beyond is None and np.any(off > exact + 0.5 * ends):  # more than rounding to the written steps explains
            beyond = start + int(np.argmax(off > exact + 0.5 * ends))
    if beyond is not None:
        steps = np.diff(t)
        median = float(np.median(steps))
        tolerance = resolution_s[1:] + resolution_s[:-1] + 2 * exact
        bad = np.flatnonzero(np.abs(steps - median) > tolerance)
        first = int(bad[0]) + 1 if len(bad) else beyond
        where = (
            f"a step of {float(steps[bad[0]]):.6g} s at row {first + 1} where the others are {median:.6g} s"
            if len(bad)
            else f"the stamps drift from a uniform clock by up to {worst:.3g} s"
        )
        _error(
            path,
            f"the time column {name!r} is unevenly spaced ({where}; the stamps are written to "
            f"{float(resolution_s[first]):.3g} s)",
        )
    if worst > exact and coarse and given_hz is None:  # rounded stamps that cannot tell one sample from the next
        _error(
            path,
            f"the time column {name!r} is written to {typical:.3g} s, too coarse for its sampling step of "
            f"{dt:.3g} s to show a missing sample: give the sampling rate",
            "--sampling-rate-hz",
        )
    from_stamps = (n - 1) / span
    if given_hz is not None:
        # the stamps fix the span to within the end stamps' resolution, so the rate to within 2 r / span
        tolerance = max(1e-3, 2 * ends / span + 1e-6)
        if abs(given_hz - from_stamps) > tolerance * from_stamps:
            _error(
                path,
                f"the sampling rate given, {given_hz:g} Hz, disagrees with the time column {name!r}, which gives "
                f"{from_stamps:.6g} Hz: give the rate or the time column, not both",
                "--sampling-rate-hz",
            )
        return given_hz
    return from_stamps
