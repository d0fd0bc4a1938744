"""A test campaign (paper Sec. 5, for many recordings): the recording sheet, each recording's squeal events,
and each event matched to the mode sheet's predicted onset frequencies.

The recording sheet (``config/recordings.tsv``, schema ``schemas/recordings.schema.yaml``) lists one recording
per row with how to read it. :func:`recording_event_rows` gives a recording's events (:mod:`squeal_delay.events`)
as table rows; :func:`match_modes` adds to each the mode whose onset frequency (the frequency of the root pair
that crosses at the minimum destabilizing delay tau*, :func:`squeal_delay.modesheet.propensity_table`) lies
nearest, or the recording's own ``mode`` where the sheet names one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "RecordingSheetError",
    "Recording",
    "read_recording_sheet",
    "RECORDING_EVENT_COLUMNS",
    "CAMPAIGN_COLUMNS",
    "recording_event_rows",
    "match_modes",
]

#: The most recordings a campaign may hold (one job each).
MAX_RECORDINGS = 5000


class RecordingSheetError(ValueError):
    """A recording sheet that cannot be used; the message names the file, the row and the column."""


@dataclass(frozen=True)
class Recording:
    """One row of the recording sheet: the file and how to read it (None: from the file)."""

    name: str
    path: str
    channel: str | None = None
    time_unit: str | None = None
    sampling_rate_hz: float | None = None
    label: str = ""
    mode: str | None = None

    def read(self, min_duration_s: float = 0.0):
        """The recording's signal (:func:`squeal_delay.signals.read_signal`)."""
        from squeal_delay.signals import read_signal

        return read_signal(
            self.path, self.sampling_rate_hz, self.channel, min_duration_s=min_duration_s, time_unit=self.time_unit
        )


def _schema() -> dict:
    from squeal_delay.specs import load_schema

    return load_schema("recordings")


def read_recording_sheet(path, mode_names=None) -> tuple[Recording, ...]:
    """The recordings of the sheet ``path``, checked (names unique, ``channel`` or ``column`` but not both, a
    ``mode`` one of ``mode_names`` where those are given). Raises :class:`RecordingSheetError`."""
    from squeal_delay.sheets import read_sheet

    rows = read_sheet(path, _schema(), "recording sheet", "recording", RecordingSheetError, MAX_RECORDINGS)
    out = []
    for row, r in enumerate(rows, start=1):
        if "channel" in r and "column" in r:
            raise RecordingSheetError(
                f"{path}: row {row} ({r['recording']}): both 'channel' and 'column' are given; they are one option"
            )
        mode = r.get("mode")
        if mode is not None and mode_names is not None and mode not in mode_names:
            raise RecordingSheetError(
                f"{path}: row {row} ({r['recording']}), column 'mode': {mode!r} is not a mode of the mode sheet "
                f"({', '.join(list(mode_names)[:10])}{', ...' if len(mode_names) > 10 else ''})"
            )
        out.append(
            Recording(
                name=r["recording"],
                path=r["path"],
                channel=r.get("channel", r.get("column")),
                time_unit=r.get("time_unit"),
                sampling_rate_hz=r.get("sampling_rate_hz"),
                label=r.get("label", ""),
                mode=mode,
            )
        )
    return tuple(out)


#: Columns of one recording's event table: the recording, then :data:`squeal_delay.events.EVENT_COLUMNS`.
RECORDING_EVENT_COLUMNS = (
    "recording",
    "label",
    "event",
    "start_s",
    "end_s",
    "peak_level",
    "center_freq_hz",
    "from_record_start",
    "to_record_end",
    "f_grow_hz",
    "f_bounded_hz",
    "drop_rel",
    "t_bounded_s",
    "f_fade_hz",
    "asymmetry",
    "sampling_rate_hz",
    "duration_s",
)

#: Columns of the campaign table: an event's row and the mode it is matched to.
CAMPAIGN_COLUMNS = RECORDING_EVENT_COLUMNS + (
    "mode",
    "mode_onset_freq_hz",
    "freq_diff_hz",
    "mode_delay_unstable",
    "mode_given",
)


def recording_event_rows(
    recording: Recording, window_s: float = 0.05, hop_s: float = 0.005, threshold: float | None = None
) -> list[dict]:
    """The squeal events of ``recording`` as rows of :data:`RECORDING_EVENT_COLUMNS` (none: no row)."""
    from squeal_delay.events import squeal_events

    sig = recording.read(min_duration_s=2 * window_s)
    events = squeal_events(sig.values, sig.sampling_rate_hz, window_s, hop_s, threshold)
    base = {
        "recording": recording.name,
        "label": recording.label,
        "sampling_rate_hz": sig.sampling_rate_hz,
        "duration_s": sig.duration_s,
    }
    return [dict(base, **e.row(i)) for i, e in enumerate(events, start=1)]


def match_modes(rows: list[dict], propensity: dict, given: dict | None = None) -> list[dict]:
    """``rows`` (event rows) with the mode each is matched to (:data:`CAMPAIGN_COLUMNS`).

    ``propensity`` is :func:`squeal_delay.modesheet.propensity_table`'s; ``given`` maps a recording to the mode
    its sheet names. An event is matched to that mode, else to the mode whose onset frequency lies nearest to
    the event's centre frequency; modes no delay destabilizes (no onset frequency) are matched only where given.
    ``freq_diff_hz`` is the event's centre frequency less the mode's onset frequency.
    """
    given = given or {}
    names = list(propensity["mode"])
    onset = np.asarray(propensity["onset_freq_hz"], dtype=float)
    tau = np.asarray(propensity["min_delay_s"], dtype=float)
    candidates = np.flatnonzero(np.isfinite(onset))
    out = []
    for row in rows:
        f = float(row["center_freq_hz"])
        mode = given.get(row["recording"])
        if mode is not None:
            i = names.index(mode)
        elif len(candidates):
            i = int(candidates[np.argmin(np.abs(onset[candidates] - f))])
        else:
            i = None
        if i is None:
            match = {"mode": None, "mode_onset_freq_hz": None, "freq_diff_hz": None, "mode_delay_unstable": None}
        else:
            f_mode = float(onset[i]) if math.isfinite(onset[i]) else None
            match = {
                "mode": names[i],
                "mode_onset_freq_hz": f_mode,
                "freq_diff_hz": None if f_mode is None else f - f_mode,
                "mode_delay_unstable": bool(math.isfinite(tau[i])),
            }
        out.append(dict(row, **match, mode_given=mode is not None))
    return out
