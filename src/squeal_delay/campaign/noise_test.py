"""A noise test over a campaign (SAE J2521, beyond the paper): every sound-pressure recording of the recording
sheet cut into its brake applications and each judged (:mod:`squeal_delay.signals.noise`), the squeals matched to
the modes the analysis predicts, and the occurrence over the test.

- :func:`recording_application_rows`: one recording's applications as rows of :data:`APPLICATION_TABLE_COLUMNS`:
  the recording's sound read a block at a time in Pa (its sensitivity from the sheet, or the unit its file names),
  the applications from its trigger channel (or the whole record as one), each with its class, LAFmax, dominant
  tone and conditions; each squeal with the paper's six time-frequency metrics (Sec. 5,
  :func:`squeal_delay.signals.events.tf_metrics`), computed on its span.
- :func:`match_squeals`: each squeal with the mode of the mode sheet whose onset frequency (the frequency that
  crosses at the mode's minimum destabilizing delay) lies nearest, matched when within a relative tolerance.
- :func:`campaign_occurrence`: the occurrence overall, per recording (a section of the test), per one-third-octave
  band and per bin of brake pressure, speed and temperature (:data:`CAMPAIGN_OCCURRENCE_COLUMNS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError, RecordingSheetError, SignalError
from squeal_delay.io import read_csv_rows
from squeal_delay.signals.events import tf_metrics
from squeal_delay.signals.levels import physical_values
from squeal_delay.signals.noise import SQUEAL_BANDS_HZ, Application, NoiseCriteria, noise_test, third_octave_bands
from squeal_delay.signals.streams import open_stream
from squeal_delay.signals.timefreq import METRIC_KEYS

__all__ = [
    "APPLICATION_TABLE_COLUMNS",
    "BIN_BY",
    "CAMPAIGN_OCCURRENCE_COLUMNS",
    "CONDITIONS",
    "MATCH_COLUMNS",
    "NoiseTestSpec",
    "campaign_occurrence",
    "gather_application_tables",
    "match_squeals",
    "open_noise_record",
    "recording_application_rows",
    "read_occurrence_table",
    "squeal_metrics",
    "test_band_hz",
]

#: The conditions of a brake application, read from the channels the sheet names for them.
CONDITIONS = ("pressure", "speed", "temperature")

#: Which value of a condition bins an application: the pressure's mean over it; the speed and the temperature at
#: its start (as SAE J2521 names a stop by its initial speed and initial brake temperature).
BIN_BY = {"pressure": "mean", "speed": "at_start", "temperature": "at_start"}

#: Columns of an application's row in a campaign: the recording, the judgement, the conditions (in their channels'
#: units, named in ``<condition>_unit``), a squeal's six time-frequency metrics (Sec. 5), the record's rate.
APPLICATION_TABLE_COLUMNS = (
    ("recording", "label", "rig", "application", "start_s", "end_s", "class", "squeal", "peak_level_dBA")
    + ("peak_time_s", "freq_hz", "tonality_dB", "tone_level_dBA")
    + tuple(f"{c}_{what}" for c in CONDITIONS for what in ("at_start", "mean", "unit"))
    + METRIC_KEYS
    + ("sampling_rate_hz", "duration_s")
)

#: Columns a squeal's mode adds: the nearest predicted mode, its onset frequency, the squeal's frequency less it
#: (Hz, and relative to it), whether that lies within the tolerance, and whether the sheet named the mode.
MATCH_COLUMNS = ("mode", "mode_onset_freq_hz", "freq_diff_hz", "freq_diff_rel", "mode_matched", "mode_given")


@dataclass(frozen=True)
class NoiseTestSpec:
    """How a campaign's applications are judged (:class:`squeal_delay.signals.noise.NoiseCriteria`): the threshold
    of LAFmax (dB(A)), the squeal band (Hz; None: by each recording's rig), the window of the dominant tone (s),
    the minimum length and the hold-off of an application (s), the tolerance of a squeal's match to a mode
    (relative), and the bins of the conditions (edges in the channels' units; None: ``auto_bins`` equal bins over
    the test's range)."""

    threshold_dBA: float = 70.0
    band_hz: tuple[float, float] | None = None
    window_s: float = 0.5
    min_length_s: float = 0.5
    hold_off_s: float = 0.5
    match_tolerance_rel: float = 0.1
    pressure_bins: tuple[float, ...] | None = None
    speed_bins: tuple[float, ...] | None = None
    temperature_bins: tuple[float, ...] | None = None
    auto_bins: int = 4

    def __post_init__(self):
        if not (math.isfinite(self.match_tolerance_rel) and 0 < self.match_tolerance_rel <= 1):
            raise InputError(
                f"the tolerance must be 0 < value <= 1, got {self.match_tolerance_rel!r}",
                parameter="match_tolerance_rel",
            )
        if not (math.isfinite(self.min_length_s) and self.min_length_s >= self.window_s):
            raise InputError(
                f"the minimum length of an application must be at least the window whose spectrum judges a tone "
                f"({self.window_s:g} s), got {self.min_length_s!r}",
                parameter="min_length_s",
            )
        for name in ("pressure_bins", "speed_bins", "temperature_bins"):
            edges = getattr(self, name)
            if edges is not None and not (
                len(edges) >= 2 and all(math.isfinite(e) for e in edges) and all(np.diff(edges) > 0)
            ):
                raise InputError(
                    f"the bin edges must be two or more finite numbers, ascending, got {edges!r}", parameter=name
                )

    def criteria(self, rig: str) -> NoiseCriteria:
        """The criteria of a recording on ``rig`` (``corner``, ``no_corner``)."""
        band = self.band_hz if self.band_hz is not None else SQUEAL_BANDS_HZ[rig]
        return NoiseCriteria(self.threshold_dBA, tuple(band), self.window_s)


def _open(recording, channel: str | None, column: str, constant_ok: bool):
    try:
        return open_stream(
            recording.path, channel, recording.sampling_rate_hz, recording.time_unit, constant_ok=constant_ok
        )
    except SignalError as err:
        raise RecordingSheetError(f"recording {recording.name!r}, column {column!r}: {err}", parameter=column) from None


def squeal_metrics(sound, application: Application, to_pa) -> dict:
    """The paper's six time-frequency metrics (Sec. 5) of the loudest tonal event in ``application``'s span of
    ``sound`` (a :class:`squeal_delay.signals.streams.ChannelStream`), by :data:`METRIC_KEYS` (None where the span
    shows none), with ``reasons`` for those."""
    rate = sound.rate_hz
    part = to_pa(sound.read(int(round(application.start_s * rate)), int(round(application.end_s * rate))))
    return tf_metrics(part, rate).as_dict()


def open_noise_record(recording):
    """The channels of a sound-pressure recording (:class:`squeal_delay.campaign.recordings.Recording`), opened and
    checked before any block is read: the sound (a :class:`squeal_delay.signals.streams.ChannelStream`), the
    function that turns its numbers into Pa, the trigger channel (None: none) and the condition channels by
    condition, on the sound's clock. Raises :class:`squeal_delay.errors.RecordingSheetError` naming the recording
    and the sheet's column to blame."""
    if recording.quantity != "sound_pressure":
        raise RecordingSheetError(
            f"recording {recording.name!r} is of {recording.quantity}: only sound pressure is judged as SAE J2521 does",
            parameter="quantity",
        )
    sound = _open(recording, recording.channel, "channel", constant_ok=False)
    try:  # the calibration, before any block is read
        physical_values(np.zeros(1), "sound_pressure", sound.unit, recording.sensitivity)
    except InputError as err:
        column = "channel" if err.parameter == "unit" else "sensitivity"
        raise RecordingSheetError(
            f"recording {recording.name!r}, column {column!r}: {sound.path} ({sound.channel}): {err}", parameter=column
        ) from None

    def to_pa(values):
        return physical_values(values, "sound_pressure", sound.unit, recording.sensitivity)

    def companion(channel, column):
        stream = _open(recording, channel, column, constant_ok=True)
        if stream.length != sound.length or stream.rate_hz != sound.rate_hz:
            raise RecordingSheetError(
                f"recording {recording.name!r}, column {column!r}: {channel!r} has {stream.length} samples at "
                f"{stream.rate_hz:g} Hz and the microphone {sound.length} at {sound.rate_hz:g} Hz: they must share one "
                "clock",
                parameter=column,
            )
        return stream

    trigger = None if recording.trigger_channel is None else companion(recording.trigger_channel, "trigger_channel")
    conditions = {name: companion(ch, f"{name}_channel") for name, ch in recording.conditions.items()}
    return sound, to_pa, trigger, conditions


def recording_application_rows(recording, spec: NoiseTestSpec = NoiseTestSpec()) -> list[dict]:
    """The brake applications of ``recording`` (a sound-pressure row of the recording sheet,
    :class:`squeal_delay.campaign.recordings.Recording`) judged, as rows of :data:`APPLICATION_TABLE_COLUMNS`.
    Raises :class:`squeal_delay.errors.RecordingSheetError` naming the recording and the column to blame."""
    sound, to_pa, trigger, conditions = open_noise_record(recording)
    criteria = spec.criteria(recording.rig)
    try:
        applications = noise_test(
            sound,
            sound.rate_hz,
            criteria,
            trigger=trigger,
            trigger_above=recording.trigger_above,
            min_length_s=spec.min_length_s,
            hold_off_s=spec.hold_off_s,
            conditions=conditions,
            to_pa=to_pa,
        )
    except InputError as err:
        raise RecordingSheetError(
            f"recording {recording.name!r}: {sound.path}: {err}", parameter=err.parameter
        ) from None
    units = {name: stream.unit or "" for name, stream in conditions.items()}
    base = {
        "recording": recording.name,
        "label": recording.label,
        "rig": recording.rig,
        "sampling_rate_hz": sound.rate_hz,
        "duration_s": sound.duration_s,
    }
    rows = []
    for a in applications:
        row = dict.fromkeys(APPLICATION_TABLE_COLUMNS) | base | a.row()
        for name in CONDITIONS:
            row[f"{name}_unit"] = units.get(name)
        if a.squeal:
            metrics = squeal_metrics(sound, a, to_pa)
            row.update({k: metrics[k] for k in METRIC_KEYS})
        rows.append({k: row[k] for k in APPLICATION_TABLE_COLUMNS})
    return rows


def match_squeals(rows: list[dict], propensity: dict, tolerance_rel: float = 0.1, given: dict | None = None) -> list:
    """``rows`` (application rows) with the mode each squeal is matched to (:data:`MATCH_COLUMNS`; empty for an
    application that does not squeal).

    ``propensity`` is :func:`squeal_delay.stability.modesheet.propensity_table`'s; ``given`` maps a recording to the
    mode its sheet names. A squeal takes that mode, else the mode whose onset frequency lies nearest to its
    dominant tone; it is matched (``mode_matched``) when ``|freq_hz - onset| <= tolerance_rel * onset``. Modes no
    delay destabilizes (no onset frequency) are taken only where given.
    """
    if not (math.isfinite(tolerance_rel) and 0 < tolerance_rel <= 1):
        raise InputError(
            f"the tolerance must be 0 < value <= 1, got {tolerance_rel!r}", parameter="match_tolerance_rel"
        )
    given = given or {}
    names = list(propensity["mode"])
    onset = np.asarray(propensity["onset_freq_hz"], dtype=float)
    candidates = np.flatnonzero(np.isfinite(onset))
    out = []
    for row in rows:
        match = dict.fromkeys(MATCH_COLUMNS)
        mode = given.get(row["recording"])
        if row["squeal"]:
            f = float(row["freq_hz"])
            i = names.index(mode) if mode is not None else None
            if i is None and len(candidates):
                i = int(candidates[np.argmin(np.abs(onset[candidates] - f))])
            if i is not None:
                match["mode"] = names[i]
                if math.isfinite(onset[i]):
                    diff = f - float(onset[i])
                    match |= {
                        "mode_onset_freq_hz": float(onset[i]),
                        "freq_diff_hz": diff,
                        "freq_diff_rel": diff / float(onset[i]),
                    }
                    match["mode_matched"] = abs(diff) <= tolerance_rel * float(onset[i])
                else:
                    match["mode_matched"] = False
            match["mode_given"] = mode is not None
        out.append(dict(row) | match)
    return out


def gather_application_tables(paths) -> list[dict]:
    """The rows of every recording's application table, in the order of ``paths``, typed: text as text (None where
    empty, the label ``""``), flags as booleans, the application's number as an integer, the rest as floats."""
    units = tuple(f"{c}_unit" for c in CONDITIONS)
    return read_csv_rows(
        paths,
        text=("label",),
        optional_text=("recording", "rig", "class", "mode", *units),
        flags=("squeal", "mode_matched", "mode_given"),
        integers=("application",),
    )


#: Columns of a campaign's occurrence table: the scope (``overall``, ``recording``, ``third_octave_hz``, or a
#: condition), its name (a recording's) or bin (low, high, unit), the applications in it, the squeals among them,
#: and the percentage. A band's percentage is of all applications (the noise matrix's convention); a recording's
#: or a bin's is of its own applications.
CAMPAIGN_OCCURRENCE_COLUMNS = ("scope", "name", "low", "high", "unit", "applications", "squeals", "occurrence_percent")


def _percent(part: int, whole: int):
    return 100.0 * part / whole if whole else None


def _edges(values, given, count: int) -> list[float]:
    if given is not None:
        return [float(e) for e in given]
    lo, hi = min(values), max(values)
    if lo == hi:
        return [lo, hi]
    return [float(e) for e in np.linspace(lo, hi, count + 1)]


def campaign_occurrence(rows: list[dict], spec: NoiseTestSpec = NoiseTestSpec()) -> list[dict]:
    """The occurrence over a campaign's application rows (:data:`CAMPAIGN_OCCURRENCE_COLUMNS`): overall; per
    recording; per one-third-octave band (IEC 61260-1) of the widest squeal band of the test's rigs; per bin of
    each condition that every application has (:data:`BIN_BY`; the last bin closed).

    Raises :class:`squeal_delay.errors.InputError` where recordings give one condition in different units."""
    out = [
        {
            "scope": "overall",
            "name": "",
            "low": None,
            "high": None,
            "unit": "",
            "applications": len(rows),
            "squeals": sum(r["squeal"] for r in rows),
            "occurrence_percent": _percent(sum(r["squeal"] for r in rows), len(rows)),
        }
    ]
    for name in dict.fromkeys(r["recording"] for r in rows):
        mine = [r for r in rows if r["recording"] == name]
        squeals = sum(r["squeal"] for r in mine)
        out.append(dict(out[0], scope="recording", name=name, applications=len(mine), squeals=squeals,
                        occurrence_percent=_percent(squeals, len(mine))))  # fmt: skip
    if rows:
        for lo, _, hi in third_octave_bands(*test_band_hz(rows, spec)):
            inside = sum(r["squeal"] and lo <= r["freq_hz"] < hi for r in rows)
            out.append(dict(out[0], scope="third_octave_hz", low=lo, high=hi, unit="Hz", squeals=inside,
                            occurrence_percent=_percent(inside, len(rows))))  # fmt: skip
    for name in CONDITIONS:
        values = [r.get(f"{name}_{BIN_BY[name]}") for r in rows]
        if not rows or any(v is None for v in values):
            continue
        units = {r[f"{name}_unit"] or "" for r in rows}
        if len(units) > 1:
            raise InputError(
                f"the {name} channels of the recordings are in different units ({', '.join(sorted(units))}); bin "
                "them in one unit",
                parameter=f"{name}_channel",
            )
        unit = units.pop()
        edges = _edges(values, getattr(spec, f"{name}_bins"), spec.auto_bins)
        for k, (lo, hi) in enumerate(zip(edges[:-1], edges[1:])):
            last = k == len(edges) - 2
            inside = [r for r, v in zip(rows, values) if lo <= v < hi or (last and v == hi)]
            squeals = sum(r["squeal"] for r in inside)
            out.append(dict(out[0], scope=name, low=lo, high=hi, unit=unit, applications=len(inside),
                            squeals=squeals, occurrence_percent=_percent(squeals, len(inside))))  # fmt: skip
    return out


def test_band_hz(rows: list[dict], spec: NoiseTestSpec = NoiseTestSpec()) -> tuple[float, float]:
    """The squeal band of a test (Hz): the configured one, else the widest of its recordings' rigs (the corner's
    for a test without applications)."""
    if spec.band_hz is not None:
        return tuple(spec.band_hz)
    bands = [SQUEAL_BANDS_HZ[r["rig"]] for r in rows] or [SQUEAL_BANDS_HZ["corner"]]
    return min(b[0] for b in bands), max(b[1] for b in bands)


def read_occurrence_table(path) -> list[dict]:
    """A campaign's occurrence table (:data:`CAMPAIGN_OCCURRENCE_COLUMNS`), typed: counts as integers, bins and
    percentages as floats (None where empty)."""
    return read_csv_rows([path], text=("scope", "name", "unit"), integers=("applications", "squeals"))
