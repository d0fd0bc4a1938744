"""The propensity map through a real SLURM cluster (single node, started by tests/slurm/cluster.sh).

Marked ``slurm`` and skipped unless SQUEAL_SLURM_CLUSTER=1: `make test-slurm` starts the cluster, runs these
tests and stops it (.ci/run does this after `make test`).
"""

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = [
    pytest.mark.slurm,
    pytest.mark.skipif(os.environ.get("SQUEAL_SLURM_CLUSTER") != "1", reason="needs the SLURM test cluster"),
]

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
# big enough that a shard job runs for a few seconds, so that it can be killed mid-run
LARGER = "maps: {points: 100, tau_points: 100, shards: 4, threads_per_shard: 1, mem_mb_per_shard: 500}\n"
SLURM_ARGS = [
    "--profile",
    "profiles/slurm",
    "--default-resources",
    "slurm_partition=local",
    "mem_mb=500",
    "runtime=10",
    "--slurm-init-seconds-before-status-checks",
    "1",
    "--seconds-between-status-checks",
    "1",
    "--latency-wait",
    "5",
]


def copy_tree(dest: Path, config: str) -> Path:
    dest.mkdir(parents=True)
    for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs", "profiles"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, dest / name)
    (dest / "run.yaml").write_text(config)
    return dest


def snakemake(cwd: Path, *args, **kwargs):
    env = dict(os.environ, PATH=f"{SNAKEMAKE.parent}{os.pathsep}{os.environ['PATH']}")
    return subprocess.run(
        [str(SNAKEMAKE), "map_gather", "--configfile", "run.yaml", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        **kwargs,
    )


def _running_shard_job() -> str | None:
    # the executor names jobs by run and puts the rule into the comment (%k)
    out = subprocess.run(["squeue", "-h", "-t", "R", "-o", "%i %k"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        job, name = line.split(maxsplit=1)
        if "map_shard" in name:
            return job
    return None


def test_a_killed_shard_job_is_rerun_alone_and_the_map_equals_the_local_one(tmp_path):
    """A shard job killed mid-run leaves no output and no half-written file; the next run reruns the missing
    shards alone, through SLURM, and the map (table and summary) is the local run's, byte for byte."""
    work = copy_tree(tmp_path / "kill", LARGER)
    env = dict(os.environ, PATH=f"{SNAKEMAKE.parent}{os.pathsep}{os.environ['PATH']}")
    run = subprocess.Popen(
        [str(SNAKEMAKE), "map_gather", "--configfile", "run.yaml", *SLURM_ARGS],
        cwd=work,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    killed = None
    deadline = time.time() + 120
    while killed is None and time.time() < deadline and run.poll() is None:
        killed = _running_shard_job()
        time.sleep(0.2)
    assert killed is not None, "no shard job was seen running"
    subprocess.run(["scancel", killed], check=True)
    output, _ = run.communicate(timeout=600)
    assert run.returncode != 0, output[-3000:]
    shards = sorted((work / "results/maps/shards").glob("shard_*.parquet"))
    assert len(shards) < 4  # the killed shard left no output...
    assert not list((work / "results/maps/shards").glob(".*"))  # ...and no half-written temporary file
    done = {p.name: p.read_bytes() for p in shards}
    proc = snakemake(work, *SLURM_ARGS, timeout=600)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
    text = proc.stdout + proc.stderr
    assert "slurm" in text.lower()
    reran = text.count("rule map_shard:")
    assert reran == 4 - len(done), text[-3000:]  # only the missing shards ran again
    for name, content in done.items():  # what was already there is untouched
        assert (work / "results/maps/shards" / name).read_bytes() == content
    local = copy_tree(tmp_path / "kill_local", LARGER)
    assert snakemake(local, "--cores", "2").returncode == 0
    for name in ("propensity_map.parquet", "propensity_map.json"):
        assert (work / "results/maps" / name).read_bytes() == (local / "results/maps" / name).read_bytes(), name


def test_the_campaign_through_slurm_equals_the_local_campaign(tmp_path):
    """One SLURM job per recording (resources from campaign.*), gathered: the same table as a local run."""
    config = "campaign: {threads_per_job: 1, mem_mb_per_job: 500, runtime_min_per_job: 5}\n"
    env = dict(os.environ, PATH=f"{SNAKEMAKE.parent}{os.pathsep}{os.environ['PATH']}")
    target = "results/recordings/events.csv"
    runs = {}
    for name, args in (("local", ["--cores", "2"]), ("slurm", SLURM_ARGS)):
        work = copy_tree(tmp_path / name, config)
        proc = subprocess.run(
            [str(SNAKEMAKE), target, "--configfile", "run.yaml", *args],
            cwd=work,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert proc.returncode == 0, (proc.stdout + proc.stderr)[-4000:]
        runs[name] = (work, proc.stdout + proc.stderr)
    assert runs["slurm"][1].count("rule recording_events:") == 5
    assert (runs["slurm"][0] / target).read_bytes() == (runs["local"][0] / target).read_bytes()
