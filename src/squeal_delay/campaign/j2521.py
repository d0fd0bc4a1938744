"""A synthetic dynamometer squeal test with known truth, laid out like a few sections of an SAE J2521 matrix.

SYNTHETIC, NOT A MEASUREMENT: every sound is made here from a stated recipe, so that what a noise analysis should
find in it is known exactly (:func:`write_stand_in_test` returns it). Each section is one record, as a dynamometer
writes it: a microphone in Pa, the brake pressure in bar (the trigger), the speed in km/h and the rotor temperature
in degrees C, at 51.2 kHz. Drag sections hold the speed; deceleration sections bring it down during each
application. Each application lasts 3 s (pressure ramps of 0.1 s), 2 s apart, and sounds one of:

=================  =================================================================================
``squeal``         a tone in the squeal band at a stated LAFmax (dB(A)), with a slight vibrato
``soft_squeal``    the same below the 70 dB(A) threshold: quiet
``moan``           a tone below the band (low_frequency)
``brush``          wire-brush noise, band-limited 1-8 kHz, as loud as a squeal: broadband
``voice``          a voice-like sound, 16 harmonics of a pitch gliding +-25 %, as loud: broadband
``silent``         only the rig's background (about 40 dB(A)): quiet
=================  =================================================================================

One section is written as ASAM MDF4 (asammdf), the others as TDMS (npTDMS).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.signals.levels import P_REF_PA, a_weighting_db

__all__ = ["RATE_HZ", "SECTIONS", "Truth", "write_stand_in_test"]

#: The sampling rate of every channel, Hz.
RATE_HZ = 51200

#: The background noise of the rig, Pa rms (white: about 40 dB SPL).
BACKGROUND_PA = 0.002

#: (section, kind of stop, speed km/h, temperature C, pressure bar, file ending, applications as (sound, Hz, dB(A)))
SECTIONS = (
    ("drag_50kph", "drag", 50.0, 100.0, 10.0, ".tdms", (
        ("squeal", 3150.0, 82.0), ("silent", None, None), ("brush", None, 84.0), ("squeal", 1600.0, 76.0),
        ("soft_squeal", 5200.0, 66.0), ("moan", 480.0, 80.0),
    )),
    ("decel_80kph", "deceleration", 80.0, 150.0, 20.0, ".tdms", (
        ("voice", 140.0, 83.0), ("squeal", 12800.0, 78.0), ("squeal", 8100.0, 90.0), ("silent", None, None),
        ("soft_squeal", 2500.0, 64.0), ("squeal", 2050.0, 74.0),
    )),
    ("drag_hot", "drag", 30.0, 300.0, 15.0, ".mf4", (
        ("moan", 900.0, 85.0), ("squeal", 4700.0, 88.0), ("brush", None, 80.0), ("squeal", 15200.0, 72.0),
    )),
)  # fmt: skip

#: What a correct analysis calls each sound.
CLASS_OF = {
    "squeal": "squeal",
    "soft_squeal": "quiet",
    "moan": "low_frequency",
    "brush": "broadband",
    "voice": "broadband",
    "silent": "quiet",
}

APPLICATION_S, GAP_S, LEAD_S, RAMP_S = 3.0, 2.0, 1.0, 0.1


@dataclass(frozen=True)
class Truth:
    """What an analysis should find in one application: its section and file, its span (s, the trigger's), its
    class, and for a tone its frequency (Hz) and LAFmax (dB(A)); the conditions at its start."""

    section: str
    file: str
    application: int
    start_s: float
    end_s: float
    sound: str
    klass: str
    freq_hz: float | None
    level_dBA: float | None
    speed_kph_at_start: float
    temperature_C: float


def _tone_pa(level_dBA: float, f: float) -> float:
    """The rms sound pressure of a tone at ``f`` whose A-weighted level is ``level_dBA``."""
    return P_REF_PA * 10 ** ((level_dBA - float(a_weighting_db(f))) / 20)


def _sound(kind: str, f, level, t: np.ndarray, rng) -> np.ndarray:
    n = len(t)
    if kind in ("squeal", "soft_squeal", "moan"):
        phase = 2 * np.pi * f * t + 0.0005 * f / 3.0 * np.sin(2 * np.pi * 3.0 * t)  # +-0.05 % vibrato at 3 Hz
        return _tone_pa(level, f) * math.sqrt(2) * np.sin(phase)
    if kind == "brush":
        import scipy.signal

        sos = scipy.signal.butter(4, [1000.0, 8000.0], "bandpass", fs=RATE_HZ, output="sos")
        x = scipy.signal.sosfilt(sos, rng.standard_normal(n + RATE_HZ))[RATE_HZ:]
        return x / np.std(x) * P_REF_PA * 10 ** ((level - 0.5) / 20)  # about level dB(A): the band sits near 0 dB A
    if kind == "voice":
        pitch = f * (1 + 0.25 * np.sin(2 * np.pi * 4 * t))
        phase = 2 * np.pi * np.cumsum(pitch) / RATE_HZ
        x = sum(np.sin(k * phase) / k for k in range(1, 17))
        return x / np.std(x) * P_REF_PA * 10 ** ((level + 3.0) / 20)  # its low harmonics weigh little in dB(A)
    return np.zeros(n)


#: The time stamped in the MDF4 file's header and file history (a fixed one, so that two builds write the same bytes).
MDF_TIME = "2026-01-01T00:00:00+00:00"


def _write_mdf4(path: Path, t: np.ndarray, channels: dict) -> None:
    """An MDF 4.10 file of ``channels`` (name: (values, unit)) on the time master ``t`` (s), written by asammdf with
    a fixed header time and one file-history entry of that time, in place of the time of writing."""
    from datetime import datetime

    from asammdf import MDF, Signal
    from asammdf.blocks.v4_blocks import FileHistory

    stamp = datetime.fromisoformat(MDF_TIME)
    with MDF(version="4.10") as mdf:
        mdf.header.start_time = stamp
        history = FileHistory()
        history.abs_time = int(stamp.timestamp()) * 10**9
        history.tz_offset = history.daylight_save_time = 0
        history.comment = (
            "<FHcomment><TX>created: synthetic SAE J2521-like stand-in test</TX><tool_id>squeal-delay</tool_id>"
            "<tool_vendor>squeal-delay</tool_vendor><tool_version>1</tool_version></FHcomment>"
        )
        mdf.file_history.append(history)
        mdf.append([Signal(values, t, name=name, unit=unit) for name, (values, unit) in channels.items()])
        mdf.save(path, overwrite=True, add_history_block=False)


def write_stand_in_test(folder, seed: int = 2521) -> list[Truth]:
    """Write the sections (module doc) into ``folder`` (``<section>.tdms`` or ``.mf4``) and return the truth of
    every application, in order."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    truths: list[Truth] = []
    for section, stop, speed, temperature, pressure, ending, sounds in SECTIONS:
        n = int(round((2 * LEAD_S + len(sounds) * APPLICATION_S + (len(sounds) - 1) * GAP_S) * RATE_HZ))
        t = np.arange(n) / RATE_HZ
        mic = BACKGROUND_PA * rng.standard_normal(n)
        bar = np.zeros(n)
        kph = np.full(n, speed)
        celsius = np.full(n, temperature)
        for k, (kind, f, level) in enumerate(sounds):
            start = LEAD_S + k * (APPLICATION_S + GAP_S)
            a, b = int(round(start * RATE_HZ)), int(round((start + APPLICATION_S) * RATE_HZ))
            tt = t[a:b] - start
            ramp = np.clip(np.minimum(tt, APPLICATION_S - tt) / RAMP_S, 0.0, 1.0)
            bar[a:b] = pressure * ramp
            mic[a:b] += _sound(kind, f, level, tt, rng) * ramp
            if stop == "deceleration":  # from the speed to a quarter of it over the application, then back up
                kph[a:b] = speed * (1 - 0.75 * tt / APPLICATION_S)
            celsius[a:] += 5.0 if k else 0.0  # each stop heats the rotor by 5 C
            truths.append(
                Truth(
                    section,
                    section + ending,
                    k + 1,
                    start,
                    start + APPLICATION_S,
                    kind,
                    CLASS_OF[kind],
                    f if kind in ("squeal", "soft_squeal", "moan") else None,
                    level if kind in ("squeal", "soft_squeal", "moan") else None,
                    float(kph[a]),
                    float(celsius[a]),
                )
            )
        channels = {"mic": (mic, "Pa"), "pressure_bar": (bar, "bar"), "speed_kph": (kph, "km/h"),
                    "temperature_C": (celsius, "degC")}  # fmt: skip
        path = folder / (section + ending)
        if ending == ".tdms":
            from nptdms import ChannelObject, TdmsWriter

            with TdmsWriter(path) as writer:
                writer.write_segment(
                    [
                        ChannelObject("dyno", name, values.astype(np.float32 if name == "mic" else np.float64),
                                      properties={"wf_increment": 1.0 / RATE_HZ, "unit_string": unit})
                        for name, (values, unit) in channels.items()
                    ]
                )  # fmt: skip
        else:
            _write_mdf4(path, t, channels)
    return truths


if __name__ == "__main__":  # python -m squeal_delay.campaign.j2521 FOLDER: the files, and truth.csv beside them
    import sys

    from squeal_delay.io import write_csv

    out = Path(sys.argv[1] if len(sys.argv) > 1 else "j2521_stand_in")
    rows = [
        {
            "file": t.file,
            "application": t.application,
            "start_s": t.start_s,
            "end_s": t.end_s,
            "sound": t.sound,
            "class": t.klass,
            "freq_hz": t.freq_hz,
            "level_dBA": t.level_dBA,
            "speed_kph_at_start": t.speed_kph_at_start,
            "temperature_C": t.temperature_C,
        }
        for t in write_stand_in_test(out)
    ]
    write_csv(out / "truth.csv", list(rows[0]), rows)
    print(f"wrote {len(SECTIONS)} records and truth.csv ({len(rows)} applications) in {out}")
