"""Benchmark: ``squeal-delay noise`` on a long dynamometer record, in bounded memory.

A stereo float WAV at 51.2 kHz (the microphone in channel 1, brake pressure in channel 2) of 10 minutes by default,
an application of 5 s every 15 s, every other one squealing at 2.5 kHz, is written a second at a time; then
``squeal-delay noise`` judges it in a fresh process under a 2 GB address-space limit (RLIMIT_AS), best of 3.
Reported: the wall time, the factor over real time and the child's peak resident memory. Writes
results/benchmarks/noise.{json,md}. ``python benchmarks/bench_noise.py 3600`` times an hour.
"""

from __future__ import annotations

import json
import math
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"
BIN = Path(sys.executable).parent / "squeal-delay"
RATE = 51200
LIMIT = 2 << 30


def write_record(path: Path, seconds: int) -> None:
    import soundfile

    rng = np.random.default_rng(0)
    with soundfile.SoundFile(path, "w", RATE, 2, subtype="FLOAT") as handle:
        for second in range(seconds):
            t = second + np.arange(RATE) / RATE
            applied = (second % 15) in range(2, 7)
            p = 0.002 * rng.standard_normal(RATE)
            if applied and second % 30 < 15:
                p += 0.2 * math.sqrt(2) * np.sin(2 * np.pi * 2500.0 * t)
            handle.write(np.column_stack([p, np.full(RATE, 8.0 if applied else 0.0)]).astype(np.float32))


def limit() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT, LIMIT))


def main() -> int:
    seconds = int(sys.argv[1]) if len(sys.argv) > 1 else 600
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "dyno.wav"
        write_record(path, seconds)
        times, peaks = [], []
        for _ in range(3):
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            start = time.perf_counter()
            proc = subprocess.run(
                [str(BIN), "noise", str(path), "--channel", "1", "--trigger-channel", "2", "--trigger-above", "4",
                 "--format", "json"],
                capture_output=True, text=True, preexec_fn=limit,
            )  # fmt: skip
            times.append(time.perf_counter() - start)
            if proc.returncode != 0:
                print(proc.stderr, file=sys.stderr)
                return 1
            peaks.append(max(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, before))
        out = json.loads(proc.stdout)
        size = path.stat().st_size
    best = min(times)
    result = {
        "machine": cpu_model(),
        "record_s": seconds,
        "rate_hz": RATE,
        "file_bytes": size,
        "applications": len(out["applications"]),
        "occurrence_percent": out["occurrence_percent"],
        "address_space_limit_bytes": LIMIT,
        "best_wall_s": best,
        "times_real_time": seconds / best,
        "peak_rss_bytes": max(peaks) * 1024,
    }
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "noise.json", result)
    write_text(
        OUT / "noise.md",
        f"# squeal-delay noise on a {seconds} s record\n\n"
        f"{result['machine']}: {seconds} s at {RATE} Hz ({size / 1e6:.0f} MB WAV, {result['applications']} "
        f"applications) judged in {best:.1f} s (best of 3), {seconds / best:.0f} times real time, peak RSS "
        f"{result['peak_rss_bytes'] / 1e6:.0f} MB under a 2 GB address-space limit.\n",
    )
    print((OUT / "noise.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
