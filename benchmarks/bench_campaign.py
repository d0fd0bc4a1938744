"""Benchmark: the cost of one recording of a test campaign, 10 s at 25.6 kHz, in each format.

Issue 12 asks that 1000 such recordings be practical. For each format the time to read the channel
(``read_signal``) and to find and measure its events (``squeal_events``) is the best of 5, on a record of three
squeal events in noise written by the format's own library. Writes results/benchmarks/campaign.{json,md} with
the projected time of 1000 recordings on one core.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.signals.events import squeal_events  # noqa: E402
from squeal_delay.signals.measured import EventSpec, RecordSpec, read_signal, record_signal  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
FS = 25600.0
SPEC = RecordSpec(
    (EventSpec(1.0, 2.5, 1730, 1690), EventSpec(4.0, 6.0, 3140, 3100, 15.0), EventSpec(8.0, 9.0, 2480, 2450)),
    duration_s=10.0,
    seed=10,
)


def write(folder: Path, x: np.ndarray) -> dict[str, tuple[Path, str | None]]:
    import soundfile as sf
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    out = {}
    with TdmsWriter(str(folder / "r.tdms")) as writer:
        writer.write_segment([GroupObject("G"), ChannelObject("G", "Pad", x, properties={"wf_increment": 1 / FS})])
    out["TDMS"] = (folder / "r.tdms", None)
    sf.write(str(folder / "r.flac"), np.stack([x, x], axis=1) / 40, int(FS), subtype="PCM_24")
    out["FLAC 24-bit, 2 channels"] = (folder / "r.flac", "2")
    sf.write(str(folder / "r.wav"), x / 40, int(FS), subtype="PCM_24")
    out["WAV 24-bit"] = (folder / "r.wav", None)
    t = np.arange(len(x)) / FS
    (folder / "r.csv").write_text("t_s,v\n" + "".join(f"{a:.8f},{b:.9f}\n" for a, b in zip(t, x)))
    out["CSV"] = (folder / "r.csv", None)
    np.save(folder / "r.npy", x)
    out["NPY"] = (folder / "r.npy", None)
    return out


def main() -> int:
    x = record_signal(SPEC)["value"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, (path, channel) in write(Path(tmp), x).items():
            rate = FS if path.suffix == ".npy" else None
            read_s = best_time(lambda p=path, c=channel, r=rate: read_signal(p, r, c), 5, warm_up=True)
            sig = read_signal(path, rate, channel)
            events_s = best_time(lambda s=sig: squeal_events(s.values, s.sampling_rate_hz), 5, warm_up=True)
            found = len(squeal_events(sig.values, sig.sampling_rate_hz))
            rows.append(
                {
                    "format": name,
                    "read_s": read_s,
                    "events_s": events_s,
                    "events_found": found,
                    "per_1000_recordings_min": 1000 * (read_s + events_s) / 60,
                }
            )
    result = {"machine": {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]}}
    result["recording"] = {"duration_s": SPEC.duration_s, "sampling_rate_hz": FS, "events": len(SPEC.events)}
    result["formats"] = rows
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "campaign.json", result)
    m = result["machine"]
    lines = [
        "# Campaign benchmark: one recording of 10 s at 25.6 kHz",
        "",
        f"Machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}; best of 5",
        "",
        "| format | read (s) | events (s) | events found | 1000 recordings, one core (min) |",
        "|---|---:|---:|---:|---:|",
    ]
    lines += [
        f"| {r['format']} | {r['read_s']:.3f} | {r['events_s']:.3f} | {r['events_found']} | "
        f"{r['per_1000_recordings_min']:.1f} |"
        for r in rows
    ]
    write_text(OUT / "campaign.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
