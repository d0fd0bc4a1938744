"""Readers of measurement files (paper Sec. 5: the measured squeal), one per format, each by the library made for it.

=========================  ==================  ===============================================================
format                     library             channel (``channel``)                 sampling rate
=========================  ==================  ===============================================================
CSV, TSV, TXT              pandas              a column name                         the time column
Parquet                    pyarrow             a column name                         the time column
WAV, FLAC                  soundfile           a number, 1 = the first               the file's
NI TDMS (LabVIEW)          nptdms              ``channel`` or ``group/channel``      ``wf_increment``, or a
                                                                                     time channel
ASAM MDF4 (.mf4, .mdf)     asammdf             ``channel`` or ``group/channel``      the time master
                                                                                     (group a number)
UFF type 58 (.uff, .unv)   pyuff               ``id1`` or a number, 1 = the first    ``abscissa_inc``
NPY                        numpy               (one array)                           must be given
=========================  ==================  ===============================================================

Without ``channel`` the first channel that is not time is used; in a table that holds ``a_m_s2`` (what
``squeal-delay simulate`` and the pipeline write) that column, as the pipeline's own analysis does.

CSV and TSV: the delimiter (comma, semicolon, tab, or spaces) and a decimal comma are detected, a byte-order
mark is dropped, text that is not UTF-8 is read as Windows-1252 (what Excel writes in Western Europe). The time
column is ``t_s``, ``time``, ``Time [ms]``, ``t_ms``, ``time_us`` and the like; its unit comes from its name, or
from ``time_unit``. Uniform sampling is checked to the resolution the time stamps were written with: a stamp
rounded to 6 decimals passes, a missing sample fails. A time column and a ``sampling_rate_hz`` that disagree are
an error that gives both.

No reader unpickles or runs anything from a file. Every problem raises :class:`squeal_delay.errors.SignalError`
naming the file (``option`` names the command-line option where one is to blame).
"""

from __future__ import annotations

import io
import math
import re
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import SignalError

__all__ = ["FORMATS", "TIME_UNITS", "Recording", "read_recording", "time_unit_of"]

#: File endings and the format each is read as.
FORMATS = {
    ".csv": "csv",
    ".tsv": "csv",
    ".txt": "csv",
    ".parquet": "parquet",
    ".wav": "sound",
    ".flac": "sound",
    ".tdms": "tdms",
    ".mf4": "mdf",
    ".mdf": "mdf",
    ".uff": "uff",
    ".unv": "uff",
    ".npy": "npy",
}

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


# --- CSV, TSV -------------------------------------------------------------------------------------------------


def _decode(path: Path) -> str:
    from squeal_delay.io import decode_utf8

    data = path.read_bytes()
    text, problem = decode_utf8(data)
    if text is None:  # Excel in Western Europe writes Windows-1252; only the header's names are not ASCII
        text = data.decode("cp1252", errors="replace")
    if "\x00" in text[:4096]:
        _error(path, "holds NUL bytes: not a text table (is it a binary file with a .csv ending?)")
    return text


def _sniff(path, lines: list[str]) -> tuple[str, str]:
    """The delimiter (``,``, ``;``, tab, or None for runs of spaces) and the decimal mark of a table's lines."""
    header, data = lines[0], lines[1:6]
    for delimiter in ("\t", ";", ",", "|"):
        count = header.count(delimiter)
        if count and all(line.count(delimiter) == count for line in data):
            break
    else:
        if len(header.split()) > 1 and all(len(line.split()) == len(header.split()) for line in data):
            delimiter = None
        else:
            _error(
                path,
                "no delimiter found: a table needs a header line and columns separated by commas, semicolons, "
                "tabs or spaces, the same number on every line",
            )
    decimal = "."
    if delimiter != "," and any(re.search(r"\d,\d", line) for line in data):
        decimal = ","
    return delimiter, decimal


def _resolution(cells, unit_s: float, decimal: str) -> float:
    """The step the time stamps were written to, in s: 10^-d for the most decimals d any stamp shows (scaled by its
    exponent). A writer that drops trailing zeros writes 0.5 for 0.500000, exact at the other stamps' d."""
    text = cells.str.strip()
    mantissa = text.str.extract(r"^[+-]?\d*(?:[.,](\d*))?(?:[eE]([+-]?\d+))?$")
    decimals = mantissa[0].fillna("").str.len().to_numpy(dtype=float)
    exponent = mantissa[1].fillna("0").astype(float).to_numpy()
    return float(np.min(10.0 ** (exponent - decimals))) * unit_s


def _numbers(path, raw, name: str, decimal: str) -> np.ndarray:
    """Column ``raw`` (text cells) as finite floats, or a message naming the first cell that is not a number."""
    import pandas as pd

    text = raw.str.strip()
    if decimal == ",":
        text = text.str.replace(",", ".", regex=False)
    values = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)
    missing = raw.isna().to_numpy() | (text == "").to_numpy()
    spelled_nan = text.str.lower().isin(["nan", "+nan", "-nan"]).to_numpy()
    bad_text = np.isnan(values) & ~missing & ~spelled_nan
    if missing.any() or bad_text.any():
        first = int(np.argmax(missing | bad_text))
        shown = "an empty cell" if missing[first] else f"{str(raw.iloc[first])[:40]!r}"
        _error(path, f"column {name!r} holds {shown} at row {first + 1} (line {first + 2}), not a number")
    bad = ~np.isfinite(values)
    if bad.any():
        first = int(np.argmax(bad))
        _error(
            path,
            f"{int(bad.sum())} value(s) in column {name!r} are NaN or infinite (the first, {float(values[first])!r}, "
            f"at row {first + 1}, line {first + 2})",
        )
    return values


def _read_csv(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import csv

    import pandas as pd

    _check_text_size(path)
    text = _decode(path)
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        _error(path, "no header line")
    delimiter, decimal = _sniff(path, lines)
    if delimiter is None:
        header = lines[0].split()
    else:
        try:
            header = next(csv.reader([lines[0]], delimiter=delimiter, skipinitialspace=True))
        except csv.Error as err:
            _error(path, f"not readable as CSV ({err})")
    header = [h.strip() for h in header]
    if all(re.fullmatch(r"[+-]?[\d.,eE+-]+", h) for h in header):
        _error(path, "the first line holds numbers, not column names: add a header line (time first, e.g. t_s,v)")
    seen = set()
    for name in header:
        if name in seen:
            _error(path, f"the column name {name!r} appears twice in the header: give each column its own name")
        seen.add(name)
    if time_column is not None and time_column in header:
        tcol = time_column
    else:
        tcol = next((h for h in header if _is_time_name(h)), None)
    if tcol is None and rate is None:
        _error(
            path,
            f"no time column (a column named like t_s, time, 'Time [ms]' or time_us) among "
            f"{', '.join(map(repr, header))}, and no sampling rate given",
            "--sampling-rate-hz",
        )
    vcol = _choose(path, header, channel, skip=(tcol,) if tcol else ())
    if len(lines) < 2:
        _error(path, "no data rows")
    _check_samples(path, len(lines) - 1)
    usecols = [c for c in (tcol, vcol) if c is not None]
    try:
        frame = pd.read_csv(
            io.StringIO(text),
            sep=r"\s+" if delimiter is None else delimiter,
            header=0,
            names=header,
            usecols=usecols,
            dtype=str,
            keep_default_na=False,
            na_values=[""],
            skipinitialspace=True,
            skip_blank_lines=True,
            engine="c" if delimiter is not None else "python",
        )
    except (pd.errors.EmptyDataError, pd.errors.ParserError, ValueError) as err:
        _error(path, f"not readable as CSV ({str(err).strip().splitlines()[-1][:200]})")
    if frame.empty:
        _error(path, "no data rows")
    values = _numbers(path, frame[vcol], vcol, decimal)
    if tcol is None:
        return Recording(values, rate, vcol)
    unit = time_unit or time_unit_of(tcol) or "s"
    scale = TIME_UNITS[unit]
    t = _numbers(path, frame[tcol], tcol, decimal) * scale
    resolution = _resolution(frame[tcol], scale, decimal)
    return Recording(values, _uniform_rate(path, t, tcol, resolution, rate), vcol)


# --- Parquet --------------------------------------------------------------------------------------------------


def _read_parquet(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import pyarrow.parquet as pq

    try:
        handle = pq.ParquetFile(path)
        names = list(handle.schema_arrow.names)
        rows = handle.metadata.num_rows
    except Exception as err:  # pyarrow raises several kinds for a damaged file
        _error(path, f"not a readable Parquet file ({err.__class__.__name__})")
    if not names:
        _error(path, "the table has no columns")
    if len(set(names)) != len(names):
        twice = next(n for n in names if names.count(n) > 1)
        _error(path, f"the column name {twice!r} appears twice")
    _check_samples(path, rows)
    tcol = time_column if time_column in names else next((n for n in names if _is_time_name(n)), None)
    vcol = _choose(path, names, channel, skip=(tcol,) if tcol else ())
    try:
        table = handle.read(columns=[c for c in (tcol, vcol) if c is not None])
        raw = table.column(vcol).to_numpy()
        t = table.column(tcol).to_numpy() if tcol else None
    except Exception as err:
        _error(path, f"not a readable Parquet file ({err.__class__.__name__})")
    for name, data in ((vcol, raw), (tcol, t)):
        if data is not None and not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
            kind = "text or other objects" if data.dtype == object else f"{data.dtype} values"
            _error(path, f"column {name!r} holds {kind}, not numbers")
    values = np.asarray(raw, dtype=float)
    if t is None:
        return Recording(values, rate, vcol)
    t = np.asarray(t, dtype=float) * TIME_UNITS[time_unit or time_unit_of(tcol) or "s"]
    bad = ~np.isfinite(t)
    if bad.any():
        _error(path, f"the time column {tcol!r} is not finite at row {int(np.argmax(bad)) + 1}")
    return Recording(values, _uniform_rate(path, t, tcol, 0.0, rate), vcol)


# --- WAV, FLAC ------------------------------------------------------------------------------------------------


def _wav_data_end(path: Path) -> tuple[int, int] | None:
    """(end of the data chunk its header declares, file size) of a RIFF WAV, or None if it has no data chunk."""
    size = path.stat().st_size
    with open(path, "rb") as handle:
        head = handle.read(12)
        if len(head) < 12 or head[:4] not in (b"RIFF", b"RIFX") or head[8:12] != b"WAVE":
            return None
        order = "<" if head[:4] == b"RIFF" else ">"
        offset = 12
        while offset + 8 <= size:
            handle.seek(offset)
            chunk = handle.read(8)
            length = struct.unpack(order + "I", chunk[4:8])[0]
            if chunk[:4] == b"data":
                return offset + 8 + length, size
            offset += 8 + length + (length & 1)
    return None


def _channel_number(path, channel, count: int) -> int:
    """The 0-based index of the 1-based channel number ``channel`` (None: the first)."""
    if channel is None:
        return 0
    text = str(channel).strip()
    if not text.isdigit():
        _error(path, f"channels of a sound file are numbered from 1, not named: got {channel!r}", "--channel")
    number = int(text)
    if not 1 <= number <= count:
        _error(path, f"no channel {number}; the file has {count} (numbered from 1)", "--channel")
    return number - 1


def _read_sound(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import soundfile as sf

    try:
        info = sf.info(str(path))
    except Exception as err:  # libsndfile's own message says what it could not read
        _error(path, f"not a readable {path.suffix[1:].upper()} file ({str(err).split(':', 1)[-1].strip()[:160]})")
    if info.frames <= 0:
        _error(path, "the sound file holds no samples")
    if path.suffix.lower() == ".wav":
        declared = _wav_data_end(path)
        if declared is not None and declared[0] > declared[1]:
            _error(
                path, f"the WAV file is truncated: its data chunk ends at byte {declared[0]}, the file at {declared[1]}"
            )
    _check_samples(path, info.frames)
    index = _channel_number(path, channel, info.channels)
    parts, frames = [], 0
    try:
        for block in sf.blocks(str(path), blocksize=1 << 18, dtype="float64", always_2d=True):
            parts.append(block[:, index].copy())
            frames += len(block)
    except Exception as err:  # libsndfile stops where the data ends early or is mangled
        problem = str(err).split(":", 1)[-1].strip()[:160]
        _error(path, f"the sound data cannot be decoded to its end ({problem}): the file is truncated or damaged")
    if frames < info.frames:
        _error(path, f"the file is truncated: it declares {info.frames} frames and holds {frames}")
    values = np.concatenate(parts) if parts else np.zeros(0)
    if rate is not None and abs(rate - info.samplerate) > 1e-9 * info.samplerate:
        _error(
            path,
            f"the sampling rate given, {rate:g} Hz, disagrees with the file's {info.samplerate} Hz: leave it out",
            "--sampling-rate-hz",
        )
    return Recording(values, float(info.samplerate), f"channel {index + 1} of {info.channels}")


# --- TDMS -----------------------------------------------------------------------------------------------------


def _numeric(dtype) -> bool:
    return dtype is not None and (np.issubdtype(dtype, np.floating) or np.issubdtype(dtype, np.integer))


def _read_tdms(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import logging

    from nptdms import TdmsFile

    class _Collect(logging.Handler):
        def __init__(self):
            super().__init__(logging.WARNING)
            self.messages = []

        def emit(self, record):
            self.messages.append(record.getMessage())

    log = logging.getLogger("nptdms")
    collect, propagate = _Collect(), log.propagate
    log.addHandler(collect)
    log.propagate = False  # nptdms warns of a truncated file on the console, then reads what is there
    try:
        try:
            handle = TdmsFile.open(str(path))
        except Exception as err:
            _error(path, f"not a readable TDMS file ({err.__class__.__name__}: {str(err)[:160]})")
        if any("less data than expected" in m or "not a multiple of the chunk size" in m for m in collect.messages):
            handle.close()
            _error(path, "the TDMS file is truncated: its last segment holds less data than its header declares")
    finally:
        log.removeHandler(collect)
        log.propagate = propagate
    with handle:
        found = [(g.name, c.name, c) for g in handle.groups() for c in g.channels()]
        if not found:
            _error(path, "the file holds no channels")
        repeated = {n for _, n, _ in found if sum(1 for _, m, _ in found if m == n) > 1}
        label = {id(c): (f"{g}/{n}" if n in repeated else n) for g, n, c in found}
        by_label = {label[id(c)]: (g, n, c) for g, n, c in found}
        by_full = {f"{g}/{n}": (g, n, c) for g, n, c in found}
        times = {label[id(c)] for g, n, c in found if _is_time_name(n) and "wf_increment" not in c.properties}
        if channel is not None:
            chosen = by_full.get(channel) or by_label.get(channel)
            if chosen is None:
                _error(path, f"no channel {channel!r}; the channels are {', '.join(map(repr, by_label))}", "--channel")
        else:
            usable = [k for k, (_, _, c) in by_label.items() if k not in times and _numeric(c.dtype)]
            if not usable:
                _error(path, f"no channel of numbers; the channels are {', '.join(map(repr, by_label))}")
            chosen = by_label[usable[0]]
        group, name, ch = chosen
        if not _numeric(ch.dtype):
            _error(path, f"channel {name!r} holds {ch.dtype} values, not numbers", "--channel")
        _check_samples(path, len(ch))
        try:
            values = np.asarray(ch[:], dtype=float)
        except Exception as err:
            _error(path, f"channel {name!r} cannot be read ({err.__class__.__name__}: {str(err)[:160]})")
        increment = ch.properties.get("wf_increment")
        if increment is not None:
            increment = float(increment)
            if not (math.isfinite(increment) and increment > 0):
                _error(path, f"channel {name!r} has wf_increment = {increment!r}, not a step in s")
            from_file = 1.0 / increment
            if rate is not None and abs(rate - from_file) > 1e-6 * from_file:
                _error(
                    path,
                    f"the sampling rate given, {rate:g} Hz, disagrees with channel {name!r}'s wf_increment "
                    f"({from_file:.6g} Hz): leave it out",
                    "--sampling-rate-hz",
                )
            return Recording(values, from_file, f"{group}/{name}")
        clock = [c for g, n, c in found if g == group and _is_time_name(n) and c is not ch and _numeric(c.dtype)]
        if clock:
            t = np.asarray(clock[0][:], dtype=float) * TIME_UNITS[time_unit or time_unit_of(clock[0].name) or "s"]
            if len(t) != len(values):
                _error(path, f"the time channel {clock[0].name!r} has {len(t)} samples, channel {name!r} {len(values)}")
            return Recording(values, _uniform_rate(path, t, clock[0].name, 0.0, rate), f"{group}/{name}")
        if rate is None:
            _error(
                path,
                f"channel {name!r} has no wf_increment and its group no time channel: give the sampling rate",
                "--sampling-rate-hz",
            )
        return Recording(values, rate, f"{group}/{name}")


# --- MDF4 -----------------------------------------------------------------------------------------------------


def _open_quietly(opener, *args):
    """``opener(*args)``, or None and the error in words; a half-built object that complains from its __del__
    (asammdf's MDF on a damaged file) is collected with the unraisable-exception hook silenced."""
    import gc
    import sys

    hook = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        try:
            return opener(*args), None
        except Exception as err:
            problem = f"{err.__class__.__name__}: {str(err)[:160]}"
        gc.collect()
        return None, problem
    finally:
        sys.unraisablehook = hook


def _read_mdf(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import logging

    logging.getLogger("asammdf").setLevel(logging.ERROR)
    from asammdf import MDF

    with open(path, "rb") as raw:
        if raw.read(8) != b"MDF     ":
            _error(path, "not an MDF file (it does not start with the MDF identification block)")
    handle, problem = _open_quietly(MDF, str(path))
    if problem is not None:
        _error(path, f"not a readable MDF file ({problem})")
    try:
        masters = {g: handle.masters_db.get(g) for g in range(len(handle.groups))}
        found = []
        for name, places in handle.channels_db.items():
            for g, i in places:
                if masters.get(g) != i:
                    found.append((name, g, i))
        if not found:
            _error(path, "the file holds no channels beside its time masters")
        repeated = {n for n, _, _ in found if sum(1 for m, _, _ in found if m == n) > 1}
        by_label = {(f"{g}/{n}" if n in repeated else n): (n, g, i) for n, g, i in found}
        if channel is not None:
            chosen = by_label.get(channel)
            if chosen is None:
                _error(path, f"no channel {channel!r}; the channels are {', '.join(map(repr, by_label))}", "--channel")
        else:
            chosen = next(iter(by_label.values()))
        name, g, i = chosen
        _check_samples(path, int(handle.groups[g].channel_group.cycles_nr))
        try:
            sig = handle.get(name, group=g, index=i)
        except Exception as err:
            _error(path, f"channel {name!r} cannot be read ({err.__class__.__name__}: {str(err)[:160]})")
        if not _numeric(sig.samples.dtype) or sig.samples.ndim != 1:
            _error(path, f"channel {name!r} holds {sig.samples.dtype} values, not numbers", "--channel")
        values = np.asarray(sig.samples, dtype=float)
        t = np.asarray(sig.timestamps, dtype=float)
    finally:
        handle.close()
    if len(t) != len(values):
        _error(path, f"channel {name!r} has {len(values)} samples and {len(t)} time stamps")
    return Recording(values, _uniform_rate(path, t, f"time master of {name}", 0.0, rate), name)


# --- UFF type 58 ----------------------------------------------------------------------------------------------

_UFF_FUNCTION_TYPES = {0: "general", 1: "time response", 2: "auto spectrum", 3: "cross spectrum", 4: "FRF"}


def _read_uff(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import pyuff

    _check_text_size(path)
    try:
        handle = pyuff.UFF(str(path))
        types = list(handle.get_set_types())
    except Exception as err:
        _error(path, f"not a readable UFF file ({err.__class__.__name__}: {str(err)[:160]})")
    sets = [k for k, kind in enumerate(types) if int(kind) == 58]
    if not len(types):
        _error(path, "no complete data set (a UFF set ends with a line of -1): the file is truncated or empty")
    if not sets:
        _error(path, f"no data set of type 58 (the file holds types {sorted({int(k) for k in types})})")
    try:
        data = [handle.read_sets(k) for k in sets]
    except Exception as err:
        _error(path, f"a type-58 data set cannot be read ({err.__class__.__name__}: {str(err)[:160]})")
    names = [str(d.get("id1", "")).strip() or f"set {k + 1}" for k, d in enumerate(data)]
    if channel is None:
        index = 0
    elif str(channel).strip().isdigit():
        index = int(str(channel).strip()) - 1
        if not 0 <= index < len(data):
            _error(path, f"no channel {channel}; the file has {len(data)} type-58 sets (numbered from 1)", "--channel")
    elif channel in names:
        index = names.index(channel)
    else:
        _error(path, f"no channel {channel!r}; the channels (id1) are {', '.join(map(repr, names))}", "--channel")
    d = data[index]
    kind = int(d.get("func_type", 1))
    if kind != 1:
        _error(
            path,
            f"set {names[index]!r} is a {_UFF_FUNCTION_TYPES.get(kind, f'type-{kind} function')}, not a "
            "time response (function type 1)",
        )
    values = np.asarray(d["data"])
    if np.iscomplexobj(values):
        _error(path, f"set {names[index]!r} holds complex values: a time response is real")
    values = values.astype(float)
    _check_samples(path, len(values))
    if int(d.get("abscissa_spacing", 1)) == 1:
        increment = float(d.get("abscissa_inc", 0.0)) * TIME_UNITS[time_unit or "s"]
        if not (math.isfinite(increment) and increment > 0):
            _error(path, f"set {names[index]!r} has abscissa_inc = {increment!r}, not a time step")
        from_file = 1.0 / increment
        if rate is not None and abs(rate - from_file) > 1e-6 * from_file:
            _error(
                path,
                f"the sampling rate given, {rate:g} Hz, disagrees with the file's {from_file:.6g} Hz",
                "--sampling-rate-hz",
            )
        return Recording(values, from_file, names[index])
    t = np.asarray(d["x"], dtype=float) * TIME_UNITS[time_unit or "s"]
    return Recording(values, _uniform_rate(path, t, "abscissa", 0.0, rate), names[index])


# --- NPY ------------------------------------------------------------------------------------------------------


def _read_npy(path: Path, rate, channel, time_unit, time_column) -> Recording:
    with open(path, "rb") as handle:  # the header first: its shape must fit the file and the limit
        try:
            version = np.lib.format.read_magic(handle)
            reader = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
            shape, _, dtype = reader(handle)
        except ValueError as err:
            _error(path, f"not a readable NPY file ({err})")
        offset = handle.tell()
    if len(shape) != 1:
        _error(path, f"expected a 1-D array, found shape {shape}")
    if dtype.hasobject:
        _error(path, f"the array holds {dtype} values, not numbers")
    _check_samples(path, shape[0])
    needed = shape[0] * dtype.itemsize
    held = path.stat().st_size - offset
    if held < needed:
        _error(path, f"the file is truncated: its header declares {shape[0]} samples ({needed} bytes), it holds {held}")
    try:
        data = np.load(path, allow_pickle=False)
    except ValueError as err:
        _error(path, f"not a readable NPY file ({err})")
    if np.iscomplexobj(data):
        _error(path, "the array is complex: give the real signal (its imaginary part would be lost)")
    if not (np.issubdtype(data.dtype, np.floating) or np.issubdtype(data.dtype, np.integer)):
        _error(path, f"the array holds {data.dtype} values, not numbers")
    if rate is None:
        _error(path, "an NPY file carries no sampling rate: give one", "--sampling-rate-hz")
    return Recording(data.astype(float), rate, "array")


_READERS = {
    "csv": _read_csv,
    "parquet": _read_parquet,
    "sound": _read_sound,
    "tdms": _read_tdms,
    "mdf": _read_mdf,
    "uff": _read_uff,
    "npy": _read_npy,
}


def read_recording(path, sampling_rate_hz=None, channel=None, time_unit=None, time_column=None) -> Recording:
    """One channel of the measurement file ``path`` (a regular file; see the module docstring for the formats)."""
    path = Path(path)
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        _error(path, f"unknown file type {path.suffix!r}; the formats read are {', '.join(sorted(FORMATS))}")
    if time_unit is not None and time_unit not in TIME_UNITS:
        _error(path, f"unknown time unit {time_unit!r}; use one of {', '.join(TIME_UNITS)}", "--time-unit")
    return _READERS[kind](path, sampling_rate_hz, channel, time_unit, time_column)
