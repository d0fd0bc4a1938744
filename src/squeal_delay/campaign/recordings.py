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

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.campaign.j2521 import SECTIONS, write_stand_in_test
from squeal_delay.errors import InputError, RecordingSheetError
from squeal_delay.io import read_csv_rows
from squeal_delay.schemas import load_schema
from squeal_delay.signals.events import squeal_events
from squeal_delay.signals.levels import physical_values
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
    "stand_in_recordings",
    "sheet_text",
    "NOISE_COLUMNS",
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
    quantity: str = "acceleration"
    sensitivity: float | None = None
    trigger_channel: str | None = None
    trigger_above: float | None = None
    pressure_channel: str | None = None
    speed_channel: str | None = None
    temperature_channel: str | None = None
    rig: str = "corner"

    @property
    def conditions(self) -> dict:
        """The condition channels by condition (``pressure``, ``speed``, ``temperature``), those the sheet names."""
        named = {
            "pressure": self.pressure_channel,
            "speed": self.speed_channel,
            "temperature": self.temperature_channel,
        }
        return {k: v for k, v in named.items() if v is not None}

    def read(self, min_duration_s: float = 0.0):
        """The recording's signal (:func:`squeal_delay.signals.measured.read_signal`), in m/s^2 where the sheet gives
        an accelerometer's sensitivity for a channel in V."""

        sig = read_signal(
            self.path, self.sampling_rate_hz, self.channel, min_duration_s=min_duration_s, time_unit=self.time_unit
        )
        if self.sensitivity is None:
            return sig
        try:
            values = physical_values(sig.values, "acceleration", sig.unit, self.sensitivity)
        except InputError as err:
            raise RecordingSheetError(f"recording {self.name!r}: {self.path}: {err}", parameter=err.parameter) from None
        return dataclasses.replace(sig, values=values, unit="m/s^2")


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
        where = f"{path}: row {row} ({r['recording']})"
        quantity = r.get("quantity", "acceleration")
        if ("trigger_channel" in r) != ("trigger_above" in r):
            given, missing = (
                ("trigger_channel", "trigger_above") if "trigger_channel" in r else ("trigger_above", "trigger_channel")
            )
            raise RecordingSheetError(
                f"{where}: column {given!r} is given without {missing!r}; they go together", parameter=missing
            )
        if quantity != "sound_pressure":
            noise_only = [k for k in NOISE_COLUMNS if k in r]
            if noise_only:
                raise RecordingSheetError(
                    f"{where}: column {noise_only[0]!r} is for a record of sound pressure judged as SAE J2521 does; "
                    f"this recording's quantity is {quantity} (set column 'quantity' to sound_pressure)",
                    parameter=noise_only[0],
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
                quantity=quantity,
                sensitivity=r.get("sensitivity"),
                trigger_channel=r.get("trigger_channel"),
                trigger_above=r.get("trigger_above"),
                pressure_channel=r.get("pressure_channel"),
                speed_channel=r.get("speed_channel"),
                temperature_channel=r.get("temperature_channel"),
                rig=r.get("rig", "corner"),
            )
        )
    return tuple(out)


#: The sheet's columns that only a record of sound pressure takes (its brake applications, its conditions, its rig).
NOISE_COLUMNS = ("trigger_channel", "trigger_above", "pressure_channel", "speed_channel", "temperature_channel", "rig")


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


#: The columns of the stand-in campaign's recording sheet.
STAND_IN_SHEET_COLUMNS = ("recording", "path", "channel", "label", "quantity") + NOISE_COLUMNS


def stand_in_recordings(folder) -> dict[str, Recording]:
    """The bundled stand-in campaign's recordings, by name, with their files in ``folder``: the records of
    :data:`STAND_IN_CAMPAIGN` (acceleration, their squeal events found as in Sec. 5) and the sections of the
    synthetic SAE J2521-like noise test (:mod:`squeal_delay.campaign.j2521`: sound pressure, brake applications
    where the brake pressure exceeds 1 bar)."""
    folder = Path(folder).as_posix()
    out = {
        name: Recording(name, f"{folder}/{file}", channel, label=label)
        for name, file, channel, label, _ in STAND_IN_CAMPAIGN
    }
    for section, stop, speed, temperature, pressure, ending, sounds in SECTIONS:
        kind = "TDMS" if ending == ".tdms" else "MDF4"
        out[section] = Recording(
            section,
            f"{folder}/{section}{ending}",
            "mic",
            label=f"J2521-like section: {len(sounds)} {stop} stops {'from' if stop == 'deceleration' else 'at'} "
            f"{speed:g} km/h, {pressure:g} bar, rotor from {temperature:g} C ({kind}, synthetic)",
            quantity="sound_pressure",
            trigger_channel="pressure_bar",
            trigger_above=1.0,
            pressure_channel="pressure_bar",
            speed_channel="speed_kph",
            temperature_channel="temperature_C",
        )
    return out


def sheet_text(recordings) -> str:
    """The recording sheet of ``recordings`` (:class:`Recording`), in :data:`STAND_IN_SHEET_COLUMNS`."""
    lines = ["\t".join(STAND_IN_SHEET_COLUMNS)]
    for r in recordings:
        noise = r.quantity == "sound_pressure"
        cells = [r.name, r.path, r.channel or "", r.label, r.quantity]
        cells += [
            "" if v is None or not noise else (f"{v:g}" if isinstance(v, float) else str(v))
            for v in (getattr(r, k) for k in NOISE_COLUMNS)
        ]
        lines.append("\t".join(cells))
    return "\n".join(lines) + "\n"


def write_stand_in_campaign(folder) -> str:
    """Write the stand-in campaign's recordings into ``folder``, each with its format's own library, and return
    its recording sheet's text (:func:`stand_in_recordings`, paths inside ``folder``). Deterministic: the same bytes
    on every run."""
    import soundfile as sf
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    write_stand_in_test(folder)
    for _, file, _, _, spec in STAND_IN_CAMPAIGN:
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
    return sheet_text(stand_in_recordings(folder).values())


def gather_event_tables(paths) -> list[dict]:
    """The rows of every recording's event table (:data:`RECORDING_EVENT_COLUMNS`), in the order of ``paths``,
    typed: numbers as floats (None where empty), flags as booleans. Only the small tables are read."""
    return read_csv_rows(
        paths, text=("recording", "label"), flags=("from_record_start", "to_record_end"), integers=("event",)
    )


def read_campaign_table(path):
    """The campaign table (:data:`CAMPAIGN_COLUMNS`) as a pandas DataFrame, text kept as text."""
    import pandas as pd

    return pd.read_csv(path, keep_default_na=False, na_values=[""], dtype={"recording": str, "label": str, "mode": str})
