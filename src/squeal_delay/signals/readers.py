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
mark is dropped, UTF-16 with its mark is read (Excel's "Unicode text"), text that is not UTF-8 is read as
Windows-1252 (what Excel writes in Western Europe). The time column is ``t_s``, ``time``, ``Time [ms]``, ``t_ms``,
``time_us`` and the like; its unit comes from its name, or from ``time_unit``. Uniform sampling is checked to the
resolution each time stamp was written with: a stamp rounded to 6 decimals passes, and so does a table written
to significant digits; a missing sample fails. A Parquet time column of timestamps or durations is read in
seconds from its first stamp. A time column and a ``sampling_rate_hz`` that disagree are an error that gives
both.

No reader unpickles or runs anything from a file. Every problem raises :class:`squeal_delay.errors.SignalError`
naming the file (``option`` names the command-line option where one is to blame).
"""

from __future__ import annotations

from pathlib import Path

from squeal_delay.signals.instruments import _channel_number, _read_mdf, _read_sound, _read_tdms, _read_uff
from squeal_delay.signals.samples import TIME_UNITS, Recording, _error
from squeal_delay.signals.tables import _read_csv, _read_npy, _read_parquet

__all__ = ["FORMATS", "read_recording", "probe_recording"]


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


def probe_recording(path, channel=None) -> None:
    """Check, without reading the samples, what can be checked of ``path`` before a job reads it: an ending of a
    format read, and for a sound file a readable header and a channel numbered within it, for an NPY file a
    readable header. Raises :class:`squeal_delay.errors.SignalError` naming the file (the workflow's start check
    of every recording of a recording sheet; a job finds the rest).
    """
    path = Path(path)
    kind = FORMATS.get(path.suffix.lower())
    if kind is None:
        _error(
            path,
            f"unknown file type {path.suffix or '(no ending)'!r}; the formats read are {', '.join(sorted(FORMATS))}",
        )
    if kind == "sound":
        import soundfile as sf

        try:
            info = sf.info(str(path))
        except Exception as err:  # libsndfile's own message says what it could not read
            _error(path, f"not a readable {path.suffix[1:].upper()} file ({str(err).split(':', 1)[-1].strip()[:160]})")
        _channel_number(path, channel, info.channels)
    elif kind == "npy":
        import numpy as np

        with open(path, "rb") as handle:
            try:
                version = np.lib.format.read_magic(handle)
                (np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0)(
                    handle
                )
            except ValueError as err:
                _error(path, f"not a readable NPY file ({err})")
