"""A test campaign (paper Sec. 5, for many recordings): the recording sheet, each recording's squeal events,
and each event matched to the mode sheet's predicted onset frequencies.

The recording sheet (``config/recordings.tsv``, schema ``schemas/recordings.schema.yaml``) lists one recording
per row with how to read it. :func:`recording_event_rows` gives a recording's events
(:mod:`squeal_delay.signals.events`)
as table rows; :func:`match_modes` adds to each the mode whose onset frequency (the frequency of the root pair
that crosses at the minimum destabilizing delay tau*, :func:`squeal_delay.stability.modesheet.propensity_table`) lies
nearest, or the recording's own ``mode`` where the sheet names one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import RecordingSheetError
from squeal_delay.schemas import load_schema
from squeal_delay.signals.events import squeal_events
from squeal_delay.signals.measured import EventSpec, RecordSpec, read_signal, record_signal

__all__ = [
    "Recording",
    "read_recording_sheet",
    "RECORDING_EVENT_COLUMNS",
    "CAMPAIGN_COLUMNS",
    "recording_event_rows",
    "match_modes",
    "STAND_IN_CAMPAIGN",
    "write_stand_in_campaign",
    "gather_event_tables",
    "read_campaign_table",
]

#: The most recordings a campaign may hold (one job each).
MAX_RECORDINGS = 5000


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
        """The recording's signal (:func:`squeal_delay.signals.measured.read_signal`)."""

        return read_signal(
            self.path, self.sampling_rate_hz, self.channel, min_duration_s=min_duration_s, time_unit=self.time_unit
        )


def _schema() -> dict:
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


#: Columns of one recording's event table: the recording, then :data:`squeal_delay.signals.events.EVENT_COLUMNS`.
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

    ``propensity`` is :func:`squeal_delay.stability.modesheet.propensity_table`'s; ``given`` maps a recording to
    the mode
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


# --- the bundled stand-in campaign --------------------------------------------------------------------------

#: The stand-in campaign's recordings: (name, file, channel, label, record). Closed-form events in seeded
#: noise (:class:`squeal_delay.signals.measured.RecordSpec`), not measurements; each in a format rigs write.
STAND_IN_CAMPAIGN = (
    (
        "dyno_01",
        "dyno_01.tdms",
        "Brake/Accel_pad",
        "dyno, one squeal (TDMS)",
        RecordSpec((EventSpec(0.35, 0.65, 1730.0, 1690.0),), duration_s=1.0, seed=1),
    ),
    (
        "dyno_02",
        "dyno_02.flac",
        "2",
        "dyno, two squeals at two pitches (24-bit FLAC, channel 2 of 3)",
        RecordSpec(
            (EventSpec(0.3, 0.55, 1730.0, 1695.0, 15.0), EventSpec(1.2, 1.6, 3140.0, 3100.0, 25.0)),
            duration_s=2.0,
            seed=2,
        ),
    ),
    (
        "dyno_03",
        "dyno_03.uff",
        "Accel pad",
        "dyno, squealing throughout (UFF 58)",
        RecordSpec((EventSpec(-1.0, 5.0, 1735.0, 1700.0),), duration_s=1.0, seed=3),
    ),
    (
        "vehicle_01",
        "vehicle_01.csv",
        None,
        "vehicle, no squeal (semicolon CSV, time in ms)",
        RecordSpec((), duration_s=1.0, seed=4),
    ),
    (
        "vehicle_02",
        "vehicle_02.wav",
        "1",
        "vehicle, squeal to the end of the record (24-bit WAV)",
        RecordSpec((EventSpec(0.5, 5.0, 2480.0, 2450.0, 10.0),), duration_s=1.0, seed=5),
    ),
)


def write_stand_in_campaign(folder) -> str:
    """Write the stand-in campaign's recordings into ``folder``, each with its format's own library, and return
    its recording sheet's text (paths inside ``folder``). Deterministic: the same bytes on every run."""
    import soundfile as sf
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    lines = ["recording\tpath\tchannel\tlabel"]
    for name, file, channel, label, spec in STAND_IN_CAMPAIGN:
        x = record_signal(spec)["value"]
        fs = spec.sampling_rate_hz
        path = folder / file
        if file.endswith(".tdms"):
            props = {"wf_increment": 1.0 / fs, "wf_start_offset": 0.0, "unit_string": "m/s^2"}
            with TdmsWriter(str(path)) as writer:
                writer.write_segment(
                    [
                        GroupObject("Brake"),
                        ChannelObject("Brake", "Pressure_bar", np.full(len(x), 12.0), properties=props),
                        ChannelObject("Brake", "Accel_pad", x, properties=props),
                    ]
                )
        elif file.endswith(".flac"):  # three channels, the squeal on the second, full scale at 40 m/s^2
            sf.write(str(path), np.stack([0.2 * x, x, 0.5 * x], axis=1) / 40.0, int(fs), subtype="PCM_24")
        elif file.endswith(".wav"):
            sf.write(str(path), x / 40.0, int(fs), subtype="PCM_24")
        elif file.endswith(".uff"):
            import pyuff

            t = np.arange(len(x)) / fs
            data = pyuff.prepare_58(
                func_type=1,
                rsp_node=1,
                rsp_dir=3,
                ref_node=0,
                ref_dir=0,
                id1="Accel pad",
                data=x,
                x=t,
                abscissa_spacing=1,
                abscissa_inc=1.0 / fs,
                abscissa_min=0.0,
                ord_data_type=4,
                orddenom_spec_data_type=0,
                abscissa_spec_data_type=17,
                ordinate_spec_data_type=12,
                z_axis_spec_data_type=0,
            )
            pyuff.UFF(str(path)).write_sets([data], mode="overwrite")
        elif file.endswith(".csv"):  # as German Excel writes it: semicolons, decimal commas, time in ms
            t_ms = np.arange(len(x)) / fs * 1000.0
            rows = "".join(f"{a:.6f};{b:.9f}\n".replace(".", ",") for a, b in zip(t_ms, x))
            path.write_text("Zeit [ms];Beschleunigung [m/s2]\n" + rows, encoding="utf-8")
        lines.append(f"{name}\t{path.as_posix()}\t{channel or ''}\t{label}")
    return "\n".join(lines) + "\n"


def gather_event_tables(paths) -> list[dict]:
    """The rows of every recording's event table (:data:`RECORDING_EVENT_COLUMNS`), in the order of ``paths``,
    typed: numbers as floats (None where empty), flags as booleans. Only the small tables are read."""
    import csv

    text_columns = {"recording", "label"}
    flags = {"from_record_start", "to_record_end"}
    rows = []
    for path in paths:
        with open(path, newline="", encoding="utf-8") as handle:
            for raw in csv.DictReader(handle):
                row = {}
                for k, v in raw.items():
                    if k in text_columns:
                        row[k] = v
                    elif k in flags:
                        row[k] = v == "true"
                    elif k == "event":
                        row[k] = int(v)
                    else:
                        row[k] = float(v) if v != "" else None
                rows.append(row)
    return rows


def read_campaign_table(path):
    """The campaign table (:data:`CAMPAIGN_COLUMNS`) as a pandas DataFrame, text kept as text."""
    import pandas as pd

    return pd.read_csv(path, keep_default_na=False, na_values=[""], dtype={"recording": str, "label": str, "mode": str})
