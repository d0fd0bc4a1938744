"""Signals in the files of sound cards and data acquisition: WAV and FLAC (libsndfile), NI TDMS (npTDMS), ASAM MDF4
(asammdf) and UFF58 (pyuff), each read by the library made for it.
"""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np

from squeal_delay.signals.samples import (
    MAX_UFF_BYTES,
    TIME_UNITS,
    Recording,
    _check_samples,
    _check_text_size,
    _error,
    _is_time_name,
    _uniform_rate,
    time_unit_of,
)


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
            return Recording(values, from_file, f"{group}/{name}", _tdms_unit(ch))
        clock = [c for g, n, c in found if g == group and _is_time_name(n) and c is not ch and _numeric(c.dtype)]
        if clock:
            t = np.asarray(clock[0][:], dtype=float) * TIME_UNITS[time_unit or time_unit_of(clock[0].name) or "s"]
            if len(t) != len(values):
                _error(path, f"the time channel {clock[0].name!r} has {len(t)} samples, channel {name!r} {len(values)}")
            return Recording(
                values, _uniform_rate(path, t, clock[0].name, 0.0, rate), f"{group}/{name}", _tdms_unit(ch)
            )
        if rate is None:
            _error(
                path,
                f"channel {name!r} has no wf_increment and its group no time channel: give the sampling rate",
                "--sampling-rate-hz",
            )
        return Recording(values, rate, f"{group}/{name}", _tdms_unit(ch))


def _tdms_unit(channel) -> str | None:
    """The unit a TDMS channel names (``unit_string``, as LabVIEW and npTDMS write it), or None."""
    unit = channel.properties.get("unit_string")
    return str(unit).strip() or None if unit is not None else None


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
        unit = str(sig.unit or "").strip() or None
    finally:
        handle.close()
    if len(t) != len(values):
        _error(path, f"channel {name!r} has {len(values)} samples and {len(t)} time stamps")
    return Recording(values, _uniform_rate(path, t, f"time master of {name}", 0.0, rate), name, unit)


_UFF_FUNCTION_TYPES = {0: "general", 1: "time response", 2: "auto spectrum", 3: "cross spectrum", 4: "FRF"}


def _read_uff(path: Path, rate, channel, time_unit, time_column) -> Recording:
    import pyuff

    _check_text_size(path, MAX_UFF_BYTES)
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
