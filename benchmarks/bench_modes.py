"""Benchmark: the mode sheet's propensity table for sheets of 10 to 10 000 modes (read, check, closed form).

The issue's target is a 10 000-mode sheet in seconds. Times are best of 5: reading and checking the sheet
(row by row against its schema), the vectorized closed form (regime, tau*, onset frequency), and the whole
command `squeal-delay propensity SHEET --format csv` (interpreter start-up included, best of 3).
Writes results/benchmarks/modes.{json,md}.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import best_time, cpu_model  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet  # noqa: E402

OUT = Path(__file__).resolve().parents[1] / "results" / "benchmarks"


def write_sheet(path: Path, count: int) -> None:
    rng = np.random.default_rng(count)
    lines = ["mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\tlabel"]
    for i in range(count):
        lines.append(f"m{i}\t{rng.uniform(500, 9000)!r}\t{rng.uniform(0.001, 0.05)!r}\t{rng.uniform(1e6, 5e8)!r}\t")
    path.write_text("\n".join(lines) + "\n")


def main() -> int:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for count in (10, 100, 1000, 10_000):
            path = Path(tmp) / f"s{count}.tsv"
            write_sheet(path, count)
            read_s = best_time(lambda p=path: read_mode_sheet(p), 5, warm_up=True)
            sheet = read_mode_sheet(path)
            table_s = best_time(lambda s=sheet: propensity_table(s), 5, warm_up=True)
            command = [str(Path(sys.executable).parent / "squeal-delay"), "propensity", str(path), "--format", "csv"]
            cli_s = best_time(lambda c=command: subprocess.run(c, check=True, capture_output=True), 3)
            rows.append({"modes": count, "read_s": read_s, "table_s": table_s, "command_s": cli_s})
    result = {"machine": {"processor": cpu_model(), "cpus": os.cpu_count(), "python": sys.version.split()[0]}}
    result["sheets"] = rows
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "modes.json", result)
    m = result["machine"]
    lines = [
        "# Mode sheet benchmark",
        "",
        f"Machine: {m['processor']}, {m['cpus']} CPUs, Python {m['python']}",
        "",
        "| modes | read and check (s) | closed form (s) | whole command (s) |",
        "|---:|---:|---:|---:|",
    ]
    lines += [f"| {r['modes']} | {r['read_s']:.4g} | {r['table_s']:.3g} | {r['command_s']:.3g} |" for r in rows]
    write_text(OUT / "modes.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
