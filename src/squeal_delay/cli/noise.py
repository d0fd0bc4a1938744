"""``noise``: the brake applications of a recording judged as SAE J2521 counts squeal (docs/noise.md)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from squeal_delay.cli.options import bounded_type, number_type
from squeal_delay.errors import InputError, SignalError, UsageError
from squeal_delay.io import csv_text, json_text


def add_noise_command(sub) -> None:
    """The ``noise`` subcommand's options."""
    p = sub.add_parser(
        "noise",
        help="squeal as brake test labs count it (SAE J2521): applications, dB(A), tonality, occurrence",
        description="Judge the brake applications of a recording as a dynamometer squeal test does (SAE J2521): "
        "each application's A-weighted Fast level LAFmax (IEC 61672-1, dB re 20 uPa) and its dominant tone, the "
        "prominent tone (ECMA-418-1 tone-to-noise ratio; its formulas also above the standard's 11.2 kHz) of the "
        "largest A-weighted level in the window around the level's peak. An application squeals when LAFmax reaches "
        "the threshold and the dominant tone lies in the squeal band; loud tonal noise below the band is "
        "low_frequency (moan), loud noise without a prominent tone broadband, the rest quiet. Applications are "
        "where the trigger channel exceeds its level (spans closer than the hold-off merged, shorter than the "
        "minimum length dropped); without a trigger the whole record is one application. The channel is sound "
        "pressure in Pa, or in V with --sensitivity-V-per-Pa.",
    )
    p.add_argument(
        "file",
        metavar="RECORDING",
        help="the recording: .csv, .tsv, .txt, .parquet, .wav, .flac, .tdms, .mf4, .mdf, .uff, .unv or .npy",
    )
    p.add_argument(
        "--channel", "--column", dest="channel", metavar="NAME", help="the microphone's channel (as tf-metrics)"
    )
    p.add_argument(
        "--sampling-rate-hz",
        type=bounded_type("positive", "Hz"),
        metavar="FS",
        help="sampling rate, Hz (> 0); needed for .npy and for a table without a time column",
    )
    p.add_argument("--time-unit", choices=("s", "ms", "us", "ns"), help="unit of a table's time column")
    p.add_argument(
        "--sensitivity-V-per-Pa",
        dest="sensitivity_V_per_Pa",
        type=bounded_type("positive", "V/Pa"),
        metavar="S",
        help="the microphone's sensitivity, V/Pa (> 0), for a channel in V; without it the channel is in Pa",
    )
    p.add_argument(
        "--trigger-channel", metavar="NAME", help="the channel that marks the applications (brake pressure, speed)"
    )
    p.add_argument(
        "--trigger-above",
        type=number_type,
        metavar="X",
        help="an application is where the trigger channel exceeds X (its unit); needed with --trigger-channel",
    )
    p.add_argument(
        "--condition-channel",
        action="append",
        metavar="NAME",
        help="a channel of the test's conditions (brake pressure, speed, temperature), read at each application's "
        "start and averaged over it (columns NAME_at_start and NAME_mean); repeat it for each",
    )
    p.add_argument(
        "--min-length-s",
        type=bounded_type("nonnegative", "s"),
        default=0.5,
        metavar="T",
        help="applications shorter than T are dropped, s (default 0.5)",
    )
    p.add_argument(
        "--hold-off-s",
        type=bounded_type("nonnegative", "s"),
        default=0.5,
        metavar="T",
        help="trigger spans closer than T are one application, s (default 0.5)",
    )
    p.add_argument(
        "--rig",
        choices=("corner", "no_corner"),
        default="corner",
        help="corner: a full suspension corner or axle, squeal band 1.25-16 kHz (default); no_corner: 2-16 kHz",
    )
    p.add_argument("--band-hz", metavar="LO,HI", help="the squeal band, Hz, in place of the rig's (e.g. 1000,18000)")
    p.add_argument(
        "--threshold-dBA",
        dest="threshold_dBA",
        type=number_type,
        default=70.0,
        metavar="L",
        help="an application squeals from LAFmax >= L, dB(A) re 20 uPa (default 70, SAE J2521's)",
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv: one row per application; json: the applications and the occurrence)",
    )
    p.add_argument(
        "--figure",
        metavar="FILE.png",
        help="also draw the noise matrix (each application's tone against its LAFmax) and the occurrence by "
        "one-third-octave band into FILE.png, and FILE.svg beside it",
    )
    p.set_defaults(handler=run_noise)


def _band(text: str | None, rig: str) -> tuple[float, float]:
    from squeal_delay.signals.noise import SQUEAL_BANDS_HZ

    if text is None:
        return SQUEAL_BANDS_HZ[rig]
    parts = text.split(",")
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise UsageError("--band-hz", f"must be two frequencies LO,HI in Hz, got {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise UsageError("--band-hz", f"must be 0 < LO < HI (Hz), got {text!r}")
    return lo, hi


def _companion(args, sound, channel: str, option: str):
    """Another channel of the recording on the microphone's clock (a trigger or a condition), as a stream: any
    finite values, constant ones too (no brake applied)."""
    from squeal_delay.signals.streams import open_stream

    try:
        stream = open_stream(sound.path, channel, args.sampling_rate_hz, args.time_unit, constant_ok=True)
    except SignalError as err:
        raise UsageError(option, str(err)) from None
    if stream.length != sound.length or stream.rate_hz != sound.rate_hz:
        raise UsageError(
            option,
            f"{channel!r} has {stream.length} samples at {stream.rate_hz:g} Hz and the microphone {sound.length} at "
            f"{sound.rate_hz:g} Hz: they must share one clock",
        )
    return stream


def run_noise(args) -> str:
    """noise: the applications of a recording judged as SAE J2521 counts squeal, and the occurrence."""
    from squeal_delay.signals.levels import sound_pressure_pa
    from squeal_delay.signals.noise import (
        APPLICATION_COLUMNS,
        NoiseCriteria,
        noise_test,
        occurrence_percent,
        occurrence_table,
    )
    from squeal_delay.signals.streams import open_stream

    if args.figure is not None and Path(args.figure).suffix.lower() != ".png":
        raise UsageError("--figure", f"must name a .png file (its .svg is written beside it), got {args.figure!r}")
    if (args.trigger_channel is None) != (args.trigger_above is None):
        missing = "--trigger-above" if args.trigger_above is None else "--trigger-channel"
        raise UsageError(missing, "--trigger-channel and --trigger-above go together: give both or neither")
    try:
        criteria = NoiseCriteria(args.threshold_dBA, _band(args.band_hz, args.rig))
    except InputError as err:
        raise UsageError("--threshold-dBA" if err.parameter == "threshold_dBA" else "--band-hz", str(err)) from None
    try:  # a sound file is read a block at a time (a record of hours in bounded memory), other formats whole
        sound = open_stream(args.file, args.channel, args.sampling_rate_hz, args.time_unit)
    except SignalError as err:
        raise UsageError(err.option or "RECORDING", str(err)) from None
    trigger = None
    if args.trigger_channel is not None:
        trigger = _companion(args, sound, args.trigger_channel, "--trigger-channel")
    conditions = {name: _companion(args, sound, name, "--condition-channel") for name in args.condition_channel or []}
    try:  # the calibration is checked before any block is read
        sound_pressure_pa(np.zeros(1), sound.unit, args.sensitivity_V_per_Pa)
    except InputError as err:
        option = "--channel" if err.parameter == "unit" else "--sensitivity-V-per-Pa"  # the unit is the channel's
        raise UsageError(option, f"{sound.path} ({sound.channel}): {err}") from None

    def to_pa(values):
        return sound_pressure_pa(values, sound.unit, args.sensitivity_V_per_Pa)

    if sound.duration_s > 20:
        print(f"judging {sound.duration_s:.0f} s of sound ...", file=sys.stderr, flush=True)
    try:
        applications = noise_test(
            sound,
            sound.rate_hz,
            criteria,
            trigger=trigger,
            trigger_above=args.trigger_above,
            min_length_s=args.min_length_s,
            hold_off_s=args.hold_off_s,
            conditions={name.replace("/", "_"): v for name, v in conditions.items()},
            to_pa=to_pa,
        )
    except InputError as err:
        raise UsageError("--min-length-s" if err.parameter == "min_length_s" else "RECORDING", str(err)) from None
    except SignalError as err:  # a damaged block, met while reading
        raise UsageError("RECORDING", str(err)) from None
    occurrence = occurrence_percent(applications)
    rows = [a.row() for a in applications]
    table_by_band = occurrence_table(applications, criteria.band_hz)
    if args.figure:
        from squeal_delay.plotting.noise import plot_noise_matrix
        from squeal_delay.plotting.style import save_figure

        figure = Path(args.figure)
        title = f"noise matrix of {sound.path}" + (f" ({sound.channel})" if sound.channel else "")
        save_figure(
            plot_noise_matrix(rows, table_by_band, criteria.threshold_dBA, criteria.band_hz, title),
            figure,
            figure.with_suffix(".svg"),
        )
    if args.format == "json":  # each squeal keeps the paper's six time-frequency metrics (Sec. 5, tf-metrics)
        from squeal_delay.campaign.noise_test import squeal_metrics

        for a, row in zip(applications, rows):
            if a.squeal:
                row["metrics"] = squeal_metrics(sound, a, to_pa)
        return json_text(
            {
                "recording": str(sound.path),
                "channel": sound.channel,
                "threshold_dBA": criteria.threshold_dBA,
                "band_hz": list(criteria.band_hz),
                "applications": rows,
                "occurrence_percent": occurrence,
                "occurrence_by_third_octave": [r for r in table_by_band if r["scope"] == "third_octave_hz"],
            }
        )
    if args.format == "csv":
        return csv_text(list(rows[0]) if rows else APPLICATION_COLUMNS, rows)
    where = f"{sound.path}" + (f" ({sound.channel})" if sound.channel else "")
    lo, hi = criteria.band_hz
    lines = [
        f"{where}: {sound.duration_s:.4g} s at {sound.rate_hz:g} Hz, {len(applications)} application(s); "
        f"squeal: LAFmax >= {criteria.threshold_dBA:g} dB(A) with its dominant tone in {lo:g}-{hi:g} Hz"
    ]
    heads = ["#", "start_s", "end_s", "class", "LAFmax dB(A)", "at s", "tone Hz", "TNR dB"]
    table = [
        [
            str(a.index),
            f"{a.start_s:.3f}",
            f"{a.end_s:.3f}",
            a.klass,
            f"{a.peak_level_dBA:.1f}",
            f"{a.peak_time_s:.3f}",
            "-" if a.freq_hz is None else f"{a.freq_hz:.1f}",
            "-" if a.tonality_dB is None else f"{a.tonality_dB:.1f}",
        ]
        for a in applications
    ]
    widths = [max(len(h), *(len(r[i]) for r in table)) if table else len(h) for i, h in enumerate(heads)]
    lines.append("  ".join(h.rjust(w) for h, w in zip(heads, widths)))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in table]
    lines.append(
        "occurrence: " + ("no application" if occurrence is None else f"{occurrence:.1f}% of the applications squeal")
    )
    return "\n".join(lines) + "\n"
