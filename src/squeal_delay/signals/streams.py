"""A channel read in pieces: long dynamometer records (minutes to hours at 51.2 kHz) analysed in bounded memory.

:func:`open_stream` opens one channel of a recording as a :class:`ChannelStream`, whose :meth:`ChannelStream.read`
gives any span of samples and :meth:`ChannelStream.blocks` the record block by block. Sound files (WAV, FLAC) are
read from the file a span at a time (libsndfile seeks), and so are a TDMS waveform channel (with ``wf_increment``)
and an MDF4 channel named by the user and longer than the whole-file readers take (npTDMS reads a slice of a
channel, asammdf a record range); their length is not bounded by the memory of one read. The other formats and
channels are read whole by :func:`squeal_delay.signals.measured.read_signal` (at most
:data:`squeal_delay.signals.samples.MAX_SIGNAL_SAMPLES` samples) and served from memory.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import SignalError
from squeal_delay.io import input_file_problem
from squeal_delay.signals.instruments import _channel_number, _wav_data_end
from squeal_delay.signals.measured import read_signal
from squeal_delay.signals.readers import read_recording
from squeal_delay.signals.samples import MAX_SIGNAL_SAMPLES

__all__ = ["BLOCK_SAMPLES", "MAX_STREAM_SAMPLES", "ChannelStream", "open_stream"]

#: The samples of one block (2^18: 5.1 s at 51.2 kHz, 2 MB).
BLOCK_SAMPLES = 1 << 18

#: The longest record streamed: 1e10 samples (54 hours at 51.2 kHz).
MAX_STREAM_SAMPLES = 10_000_000_000


@dataclass(frozen=True)
class ChannelStream:
    """One channel of a recording, read a span at a time: its ``path``, ``channel`` name, ``rate_hz``, ``length``
    in samples and the ``unit`` its file names (None if none)."""

    path: str
    channel: str
    rate_hz: float
    length: int
    unit: str | None
    _reader: Callable[[int, int], np.ndarray]

    @classmethod
    def of_array(cls, values, rate_hz: float, name: str = "array", unit: str | None = None) -> ChannelStream:
        """A stream over samples already in memory."""
        values = np.asarray(values, dtype=float)
        return cls(name, name, float(rate_hz), len(values), unit, lambda a, b: values[a:b])

    @property
    def duration_s(self) -> float:
        return self.length / self.rate_hz

    def read(self, start: int, stop: int) -> np.ndarray:
        """Samples ``start`` to ``stop`` (clipped to the record), checked finite."""
        start, stop = max(int(start), 0), min(int(stop), self.length)
        if stop <= start:
            return np.zeros(0)
        values = np.asarray(self._reader(start, stop), dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            raise SignalError(
                f"{self.path} ({self.channel}): sample {start + int(np.argmax(bad))} is NaN or infinite", None
            )
        return values

    def blocks(self, start: int = 0, stop: int | None = None, size: int = BLOCK_SAMPLES) -> Iterator[np.ndarray]:
        """Samples ``start`` to ``stop`` (the end by default), ``size`` at a time."""
        stop = self.length if stop is None else min(stop, self.length)
        for a in range(max(start, 0), stop, size):
            yield self.read(a, min(a + size, stop))


def _sound_stream(path: Path, channel, rate) -> ChannelStream:
    import soundfile as sf

    try:
        info = sf.info(str(path))
    except Exception as err:  # libsndfile's own message says what it could not read
        raise SignalError(
            f"{path}: not a readable {path.suffix[1:].upper()} file ({str(err).split(':', 1)[-1].strip()[:160]})"
        ) from None
    if info.frames <= 0:
        raise SignalError(f"{path}: the sound file holds no samples")
    if info.frames > MAX_STREAM_SAMPLES:
        raise SignalError(f"{path}: {info.frames:.4g} frames, more than the {MAX_STREAM_SAMPLES:.3g} streamed")
    if path.suffix.lower() == ".wav":
        declared = _wav_data_end(path)
        if declared is not None and declared[0] > declared[1]:
            raise SignalError(
                f"{path}: the WAV file is truncated: its data chunk ends at byte {declared[0]}, the file at "
                f"{declared[1]}"
            )
    if rate is not None and abs(rate - info.samplerate) > 1e-9 * info.samplerate:
        raise SignalError(
            f"{path}: the sampling rate given, {rate:g} Hz, disagrees with the file's {info.samplerate} Hz: leave it "
            "out",
            "--sampling-rate-hz",
        )
    index = _channel_number(path, channel, info.channels)

    def read(a: int, b: int) -> np.ndarray:
        try:
            with sf.SoundFile(str(path)) as handle:
                handle.seek(a)
                data = handle.read(b - a, dtype="float64", always_2d=True)
        except Exception as err:
            problem = str(err).split(":", 1)[-1].strip()[:160]
            raise SignalError(f"{path}: the sound data cannot be decoded ({problem}): the file is damaged") from None
        if len(data) < b - a:
            raise SignalError(
                f"{path}: the file is truncated: it declares {info.frames} frames and holds {a + len(data)}"
            )
        return data[:, index]

    return ChannelStream(
        str(path), f"channel {index + 1} of {info.channels}", float(info.samplerate), int(info.frames), None, read
    )


def _tdms_stream(path: Path, channel, rate) -> ChannelStream | None:
    """A TDMS channel with a ``wf_increment`` (as LabVIEW writes a waveform) past the whole-file readers' size,
    read a span at a time; None for a smaller file or a channel without one (read whole, with every check of
    :func:`squeal_delay.signals.readers.read_recording`)."""
    import math

    from nptdms import TdmsFile

    try:
        with TdmsFile.open(str(path)) as handle:
            found = [(g.name, c.name, c) for g in handle.groups() for c in g.channels()]
            chosen = [(g, n, c) for g, n, c in found if channel is not None and (f"{g}/{n}" == channel or n == channel)]
            if len(chosen) != 1:
                return None  # no channel, several of the name, or the default one: the whole-file reader decides
            group, name, ch = chosen[0]
            length, increment = len(ch), ch.properties.get("wf_increment")
            unit = ch.properties.get("unit_string")
    except Exception:
        return None  # a damaged file: the whole-file reader names the problem
    if length <= MAX_SIGNAL_SAMPLES or increment is None:
        return None
    increment = float(increment)
    if not (math.isfinite(increment) and increment > 0):
        return None
    from_file = 1.0 / increment
    if rate is not None and abs(rate - from_file) > 1e-6 * from_file:
        raise SignalError(
            f"{path}: the sampling rate given, {rate:g} Hz, disagrees with channel {name!r}'s wf_increment "
            f"({from_file:.6g} Hz): leave it out",
            "--sampling-rate-hz",
        )
    if length > MAX_STREAM_SAMPLES:
        raise SignalError(f"{path}: {length:.4g} samples, more than the {MAX_STREAM_SAMPLES:.3g} streamed")

    def read(a: int, b: int) -> np.ndarray:
        try:
            with TdmsFile.open(str(path)) as handle:
                data = np.asarray(handle[group][name][a:b], dtype=float)
        except Exception as err:
            raise SignalError(
                f"{path}: channel {name!r} cannot be read ({err.__class__.__name__}: {str(err)[:160]})"
            ) from None
        if len(data) < b - a:
            raise SignalError(f"{path}: channel {name!r} ends at sample {a + len(data)}, short of {length}")
        return data

    return ChannelStream(
        str(path), f"{group}/{name}", from_file, int(length), (str(unit).strip() or None) if unit else None, read
    )


def _mdf_stream(path: Path, channel, rate) -> ChannelStream | None:
    """An MDF4 channel named by the user, longer than the whole-file readers take, read a span at a time (asammdf's
    record offsets); its rate from its time master's first and last stamps, the first 10 000 checked uniform at
    it. None for a smaller file, a name that is missing or repeated, or a damaged file (the whole-file reader then
    names the problem)."""
    import math

    from asammdf import MDF

    if channel is None:
        return None
    try:
        with MDF(str(path)) as handle:
            places = handle.whereis(channel)
            if len(places) != 1:
                return None
            group, index = places[0]
            length = int(handle.groups[group].channel_group.cycles_nr)
            if length <= MAX_SIGNAL_SAMPLES:
                return None
            head = np.asarray(handle.get_master(group, record_offset=0, record_count=10_000), dtype=float)
            last = float(np.asarray(handle.get_master(group, record_offset=length - 1, record_count=1))[0])
            unit = handle.get(channel, group=group, index=index, record_offset=0, record_count=1).unit
    except Exception:
        return None
    step = (last - head[0]) / (length - 1)
    if not (math.isfinite(step) and step > 0) or np.max(np.abs(np.diff(head) - step)) > 1e-6 * step:
        raise SignalError(f"{path}: channel {channel!r}'s time master is not uniform: its stamps are not a rate's")
    from_file = 1.0 / step
    if rate is not None and abs(rate - from_file) > 1e-6 * from_file:
        raise SignalError(
            f"{path}: the sampling rate given, {rate:g} Hz, disagrees with channel {channel!r}'s time master "
            f"({from_file:.6g} Hz): leave it out",
            "--sampling-rate-hz",
        )
    if length > MAX_STREAM_SAMPLES:
        raise SignalError(f"{path}: {length:.4g} samples, more than the {MAX_STREAM_SAMPLES:.3g} streamed")

    def read(a: int, b: int) -> np.ndarray:
        try:
            with MDF(str(path)) as handle:
                data = handle.get(channel, group=group, index=index, record_offset=a, record_count=b - a).samples
        except Exception as err:
            raise SignalError(
                f"{path}: channel {channel!r} cannot be read ({err.__class__.__name__}: {str(err)[:160]})"
            ) from None
        return np.asarray(data, dtype=float)

    return ChannelStream(
        str(path), str(channel), from_file, length, (str(unit).strip() or None) if unit else None, read
    )


def open_stream(path, channel=None, sampling_rate_hz=None, time_unit=None, constant_ok: bool = False) -> ChannelStream:
    """One channel of the recording at ``path`` as a stream (module doc); errors as
    :func:`squeal_delay.signals.measured.read_signal`'s. ``constant_ok`` takes a channel that never changes (a
    trigger or a condition channel: no brake applied, a steady temperature), which a sound may not be."""
    if str(path).strip() == "":
        raise SignalError("the signal path is empty: give a signal file")
    path = Path(path)
    problem = input_file_problem(path)
    if problem is not None:
        raise SignalError(f"{path}: {problem}")
    if path.suffix.lower() in (".wav", ".flac"):
        return _sound_stream(path, channel, sampling_rate_hz)
    if path.suffix.lower() in (".tdms", ".mf4", ".mdf"):
        opener = _tdms_stream if path.suffix.lower() == ".tdms" else _mdf_stream
        stream = opener(path, channel, sampling_rate_hz)
        if stream is not None:
            return stream
    if constant_ok:
        rec = read_recording(path, sampling_rate_hz, channel, time_unit)
        rate = rec.sampling_rate_hz or sampling_rate_hz
        if rate is None:
            raise SignalError(f"{path}: channel {rec.channel!r} gives no sampling rate: give it", "--sampling-rate-hz")
        values = np.asarray(rec.values, dtype=float)
        return ChannelStream(str(path), rec.channel, float(rate), len(values), rec.unit, lambda a, b: values[a:b])
    sig = read_signal(path, sampling_rate_hz, channel, time_unit=time_unit)
    return ChannelStream(
        str(path),
        sig.channel,
        sig.sampling_rate_hz,
        len(sig.values),
        sig.unit,
        lambda a, b: sig.values[a:b],
    )
