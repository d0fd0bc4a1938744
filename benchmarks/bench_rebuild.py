"""Benchmark: the full rebuild in warm workers against every job in a process of its own.

A copy of the checkout is built once to fill a numba cache of its own; then each round builds it from an empty
``results/`` twice, interleaved: in warm workers (``squeal_delay.pipeline.warm``) and with ``SQUEAL_DELAY_WARM=0``.
Each build waits until the last one's worker has stopped, so that every warm build starts its worker afresh, as
a user's does. Also timed the same way: a small target (``fig07 fig14``), where a worker has little to win.
Times are wall-clock, best and all rounds. Writes results/benchmarks/rebuild.{json,md}.

    python benchmarks/bench_rebuild.py [--rounds 3] [--cores 2] [--targets all|small]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_charts import machine, machine_text  # noqa: E402

from squeal_delay.io import write_json, write_text  # noqa: E402
from squeal_delay.pipeline.warm import IDLE_S  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "results" / "benchmarks"
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
SMALL = ["fig07", "fig14"]


def copy_checkout(dest: Path) -> None:
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True, text=True).stdout
    for rel in filter(None, listed.split("\0")):
        if rel.startswith("results/") or not (ROOT / rel).is_file():
            continue
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, dest / rel)


def build(copy: Path, cache: Path, cores: int, targets: list[str], warm: bool) -> float:
    """Seconds for ``snakemake --cores N [targets]`` from an empty results/ (after the last worker has stopped)."""
    shutil.rmtree(copy / "results", ignore_errors=True)
    shutil.rmtree(copy / ".snakemake", ignore_errors=True)
    time.sleep(IDLE_S + 2)
    env = dict(os.environ, PYTHONPATH=str(copy / "src"), NUMBA_CACHE_DIR=str(cache), SQUEAL_DELAY_WARM=str(int(warm)))
    start = time.perf_counter()
    subprocess.run(
        [str(SNAKEMAKE), *targets, "--cores", str(cores), "--quiet"],
        cwd=copy,
        env=env,
        check=True,
        capture_output=True,
    )
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--targets", choices=("all", "small"), default="all")
    args = parser.parse_args()
    cases = {"small target (fig07 fig14)": SMALL}
    if args.targets == "all":
        cases = {"full rebuild": ["all"], **cases}
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench-rebuild-") as tmp:
        copy, cache = Path(tmp) / "copy", Path(tmp) / "numba-cache"
        copy_checkout(copy)
        build(copy, cache, args.cores, next(iter(cases.values())), warm=False)  # fills the numba cache
        for name, targets in cases.items():
            times = {True: [], False: []}
            for k in range(args.rounds):
                for warm in (True, False):
                    seconds = build(copy, cache, args.cores, targets, warm)
                    times[warm].append(seconds)
                    print(f"{name}, round {k + 1}, warm workers {warm}: {seconds:.1f} s", flush=True)
            rows.append({"case": name, "warm_s": times[True], "own_process_s": times[False]})
    result = {"machine": machine(), "cores": args.cores, "rounds": args.rounds, "cases": rows}
    OUT.mkdir(parents=True, exist_ok=True)
    write_json(OUT / "rebuild.json", result)
    setting = f"`snakemake --cores {args.cores}`, warm numba cache, {args.rounds} rounds interleaved"
    lines = [
        "# Rebuild benchmark",
        "",
        f"{machine_text(result['machine'])}; {setting}",
        "",
        "| case | warm workers, best (s) | a process per job, best (s) | ratio | all rounds, warm / own (s) |",
        "|---|---:|---:|---:|---|",
    ]
    for r in rows:
        warm, own = min(r["warm_s"]), min(r["own_process_s"])
        every = ", ".join(f"{w:.1f}/{o:.1f}" for w, o in zip(r["warm_s"], r["own_process_s"], strict=True))
        lines.append(f"| {r['case']} | {warm:.1f} | {own:.1f} | {own / warm:.2f} | {every} |")
    write_text(OUT / "rebuild.md", "\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
