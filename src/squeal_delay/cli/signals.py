"""``tf-metrics``: the squeal events and time-frequency metrics of a recording (Sec. 5)."""

from __future__ import annotations

import sys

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
