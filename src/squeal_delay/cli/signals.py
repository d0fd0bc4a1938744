"""``tf-metrics`` and ``noise``: the squeal events and time-frequency metrics of a recording (Sec. 5), and its brake
applications judged as SAE J2521 counts squeal."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from squeal_delay.errors import InputError, SignalError, UsageError
from squeal_delay.io import csv_text, json_text


def run_tf_metrics(args) -> str:
    from squeal_delay.signals.events import EVENT_COLUMNS, loudest_metrics, squeal_events
    from squeal_delay.signals.measured import read_signal
    from squeal_delay.signals.timefreq import METRIC_KEYS

    try:
        sig = read_signal(
            args.file, args.sampling_rate_hz, args.channel, min_duration_s=2 * args.window_s, time_unit=args.time_unit
        )
    except SignalError as err:
        raise UsageError(err.option or "FILE", str(err)) from None
    if sig.duration_s > 20:  # about 0.04 s of work a second of signal: say so where it takes a while
        print(f"searching {sig.duration_s:.0f} s of signal for squeal events ...", file=sys.stderr, flush=True)
    try:
        events = squeal_events(sig.values, sig.sampling_rate_hz, window_s=args.window_s, threshold=args.threshold)
    except InputError as err:  # a window the signal's rate cannot fill, or a spectrogram past its size limit
        option = "--window-s" if args.sampling_rate_hz is None else "--sampling-rate-hz or --window-s"
        raise UsageError(option, f"for {sig.path}: {err}") from None
    loudest = loudest_metrics(events, args.threshold).as_dict()
    if args.format == "json":  # the loudest event's metrics at the top level, as before; every event under events
        return json_text(dict(loudest, events=[e.as_dict() for e in events]))
    rows = [e.row(i) for i, e in enumerate(events, start=1)]
    if args.format == "csv":
        return csv_text(EVENT_COLUMNS, rows)
    where = f"{sig.path}" + (f" ({sig.channel})" if sig.channel else "")
    lines = [f"{where}: {len(sig.values)} samples at {sig.sampling_rate_hz:g} Hz, {len(events)} squeal event(s)"]
    if not events:
        lines.append(f"  {loudest['reasons'][METRIC_KEYS[0]]}")
        return "\n".join(lines) + "\n"
    heads = ["event", "start_s", "end_s", "peak", "center_hz", *METRIC_KEYS]
    table, notes = [], []
    for i, e in enumerate(events, start=1):
        m = e.metrics.as_dict()
        cells = [str(i), f"{e.start_s:.4f}", f"{e.end_s:.4f}", f"{e.peak_level:.4g}", f"{e.center_freq_hz:.1f}"]
        cells += ["-" if m[k] is None else f"{m[k]:.6g}" for k in METRIC_KEYS]
        table.append(cells)
        flags = [
            w for w, on in (("under way at the start", e.from_record_start), ("to the end", e.to_record_end)) if on
        ]
        if flags:
            notes.append(f"event {i}: {', '.join(flags)} of the record")
        for why in dict.fromkeys(m["reasons"].values()):  # each reason once, with the metrics it explains
            keys = [k for k in METRIC_KEYS if m["reasons"].get(k) == why]
            notes.append(f"event {i}: no {', '.join(keys)}: {why}")
    widths = [max(len(h), *(len(r[j]) for r in table)) for j, h in enumerate(heads)]
    lines.append("  ".join(h.rjust(w) for h, w in zip(heads, widths)))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in table]
    if notes:
        lines += [""] + notes
    return "\n".join(lines) + "\n"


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


def _companion(args, sig, channel: str, option: str) -> np.ndarray:
    """Another channel of the recording on the microphone's clock (a trigger or a condition): any finite values,
    constant ones too (no brake applied)."""
    from squeal_delay.signals.readers import read_recording

    try:
        rec = read_recording(sig.path, args.sampling_rate_hz, channel, args.time_unit)
    except SignalError as err:
        raise UsageError(option, str(err)) from None
    bad = ~np.isfinite(rec.values)
    if bad.any():
        raise UsageError(
            option,
            f"{sig.path} ({rec.channel}): {int(bad.sum())} value(s) are NaN or infinite (the first at sample "
            f"{int(np.argmax(bad))})",
        )
    rate = rec.sampling_rate_hz or args.sampling_rate_hz or sig.sampling_rate_hz
    if len(rec.values) != len(sig.values) or rate != sig.sampling_rate_hz:
        raise UsageError(
            option,
            f"{channel!r} has {len(rec.values)} samples at {rate:g} Hz and the microphone {len(sig.values)} at "
            f"{sig.sampling_rate_hz:g} Hz: they must share one clock",
        )
    return rec.values


def run_noise(args) -> str:
    """noise: the applications of a recording judged as SAE J2521 counts squeal, and the occurrence."""
    from squeal_delay.signals.levels import sound_pressure_pa
    from squeal_delay.signals.measured import read_signal
    from squeal_delay.signals.noise import (
        APPLICATION_COLUMNS,
        NoiseCriteria,
        noise_test,
        occurrence_percent,
        occurrence_table,
    )

    if args.figure is not None and Path(args.figure).suffix.lower() != ".png":
        raise UsageError("--figure", f"must name a .png file (its .svg is written beside it), got {args.figure!r}")
    if (args.trigger_channel is None) != (args.trigger_above is None):
        missing = "--trigger-above" if args.trigger_above is None else "--trigger-channel"
        raise UsageError(missing, "--trigger-channel and --trigger-above go together: give both or neither")
    try:
        criteria = NoiseCriteria(args.threshold_dBA, _band(args.band_hz, args.rig))
    except InputError as err:
        raise UsageError("--threshold-dBA" if err.parameter == "threshold_dBA" else "--band-hz", str(err)) from None
    try:
        sig = read_signal(args.file, args.sampling_rate_hz, args.channel, time_unit=args.time_unit)
    except SignalError as err:
        raise UsageError(err.option or "RECORDING", str(err)) from None
    trigger = None
    if args.trigger_channel is not None:
        trigger = _companion(args, sig, args.trigger_channel, "--trigger-channel")
    conditions = {name: _companion(args, sig, name, "--condition-channel") for name in args.condition_channel or []}
    try:
        pressure = sound_pressure_pa(sig.values, sig.unit, args.sensitivity_V_per_Pa)
    except InputError as err:
        raise UsageError(
            "--sensitivity-V-per-Pa" if sig.unit in (None, "V", "mV", "Pa", "mPa", "kPa") else "--channel",
            f"{sig.path} ({sig.channel}): {err}",
        ) from None
    if sig.duration_s > 20:
        print(f"judging {sig.duration_s:.0f} s of sound ...", file=sys.stderr, flush=True)
    try:
        applications = noise_test(
            pressure,
            sig.sampling_rate_hz,
            criteria,
            trigger=trigger,
            trigger_above=args.trigger_above,
            min_length_s=args.min_length_s,
            hold_off_s=args.hold_off_s,
            conditions={name.replace("/", "_"): v for name, v in conditions.items()},
        )
    except InputError as err:
        raise UsageError("--min-length-s" if err.parameter == "min_length_s" else "RECORDING", str(err)) from None
    occurrence = occurrence_percent(applications)
    rows = [a.row() for a in applications]
    table_by_band = occurrence_table(applications, criteria.band_hz)
    if args.figure:
        from squeal_delay.plotting.noise import plot_noise_matrix
        from squeal_delay.plotting.style import save_figure

        figure = Path(args.figure)
        title = f"noise matrix of {sig.path}" + (f" ({sig.channel})" if sig.channel else "")
        save_figure(
            plot_noise_matrix(rows, table_by_band, criteria.threshold_dBA, criteria.band_hz, title),
            figure,
            figure.with_suffix(".svg"),
        )
    if args.format == "json":  # each squeal keeps the paper's six time-frequency metrics (Sec. 5, tf-metrics)
        from squeal_delay.signals.events import tf_metrics

        rate = sig.sampling_rate_hz
        for a, row in zip(applications, rows):
            if a.squeal:
                part = pressure[int(round(a.start_s * rate)) : int(round(a.end_s * rate))]
                row["metrics"] = tf_metrics(part, rate).as_dict()
        return json_text(
            {
                "recording": str(sig.path),
                "channel": sig.channel,
                "threshold_dBA": criteria.threshold_dBA,
                "band_hz": list(criteria.band_hz),
                "applications": rows,
                "occurrence_percent": occurrence,
                "occurrence_by_third_octave": [r for r in table_by_band if r["scope"] == "third_octave_hz"],
            }
        )
    if args.format == "csv":
        return csv_text(list(rows[0]) if rows else APPLICATION_COLUMNS, rows)
    where = f"{sig.path}" + (f" ({sig.channel})" if sig.channel else "")
    lo, hi = criteria.band_hz
    lines = [
        f"{where}: {sig.duration_s:.4g} s at {sig.sampling_rate_hz:g} Hz, {len(applications)} application(s); "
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
