"""Warm workers (squeal_delay.pipeline.warm): a job handed over behaves as the same script run in its own process.

Each test runs a small script through the real interpreter, as Snakemake runs a rule script, and checks what a
process of its own would give: standard streams, exit status, working directory, environment, signals. Every test
module shares one worker (a tag in the environment, part of a worker's name), but those that test a new one.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from squeal_delay.pipeline import warm

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="warm workers are Linux-only")

SRC = Path(__file__).resolve().parents[2] / "src"
TAG = uuid.uuid4().hex  # this module's worker

SCRIPT = """\
import json, os, sys, time
from squeal_delay.pipeline import warm

warm.hand_over()

mode = sys.argv[1]
print(json.dumps({"pid": os.getpid(), "ppid": os.getppid(), "cwd": os.getcwd(), "tag": os.environ.get("TAG"),
                  "test": os.environ.get("PYTEST_CURRENT_TEST"),
                  "warm": warm._in_worker, "dev": sys.flags.dev_mode, "warnings": sys.warnoptions, "argv": sys.argv[1:],
                  "numpy": "numpy" in sys.modules}))
print("to stderr", file=sys.stderr)
if mode == "exit3":
    sys.exit(3)
if mode == "message":
    sys.exit("stopped: a message")
if mode == "raise":
    raise ValueError("boom")
if mode == "stdin":
    print(sys.stdin.read().upper())
if mode == "thread":
    import threading
    threading.Thread(target=lambda: (time.sleep(0.5), print("the thread's last word"))).start()
if mode == "nap":
    time.sleep(1.5)
if mode == "sleep":
    open(sys.argv[2], "w").write(str(os.getpid()))
    time.sleep(60)
"""


@pytest.fixture(scope="module")
def script(tmp_path_factory):
    """The job's script, one for the module (its folder is on the job's sys.path, part of a worker's name)."""
    path = tmp_path_factory.mktemp("scripts") / "job.py"
    path.write_text(SCRIPT)
    return path


@pytest.fixture
def job(script, tmp_path):
    """Run the script as a job: (mode, extra args, env changes, input) -> (completed process, its facts)."""
    env = {**os.environ, "PYTHONPATH": str(SRC), "TAG": TAG}

    def run(mode, *args, env_changes=None, input=None, cwd=tmp_path, options=()):
        proc = subprocess.run(
            [sys.executable, *options, str(script), mode, *args],
            env={**env, **(env_changes or {})},
            cwd=cwd,
            capture_output=True,
            text=True,
            input=input,
            timeout=120,
        )
        first = proc.stdout.splitlines()[0] if proc.stdout else "{}"
        return proc, json.loads(first)

    run.script, run.env = script, env
    return run


def gone(pid, within_s=10.0):
    """True if process ``pid`` ends within ``within_s`` seconds."""
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def test_a_job_runs_in_a_forked_child_of_one_worker_with_its_own_streams_and_directory(job, tmp_path):
    (tmp_path / "here").mkdir()
    first, facts1 = job("ok", "x y", cwd=tmp_path / "here")
    second, facts2 = job("ok")
    for proc in (first, second):
        assert proc.returncode == 0, proc.stderr
        assert proc.stderr == "to stderr\n"
    assert facts1["warm"] and facts2["warm"]
    assert facts1["ppid"] == facts2["ppid"], "the second job reuses the first one's worker"
    assert facts1["pid"] != facts2["pid"], "each job is a child of its own"
    assert facts1["cwd"] == str(tmp_path / "here") and facts2["cwd"] == str(tmp_path)
    assert facts1["argv"] == ["ok", "x y"]
    assert facts1["tag"] == job.env["TAG"]
    # left out of the worker's name, but the job's own value reaches the job
    assert facts2["test"] == job.env["PYTEST_CURRENT_TEST"]


def test_the_worker_makes_its_imports_once_it_has_served_two_jobs(job):
    _, first = job("ok", env_changes={"TAG": TAG + "-imports"})
    assert first["warm"] and not first["numpy"], "a bare worker: the first job imports what it needs itself"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        _, later = job("ok", env_changes={"TAG": TAG + "-imports"})
        assert later["ppid"] == first["ppid"]
        if later["numpy"]:
            break
        time.sleep(0.2)
    assert later["numpy"], "the worker has imported NumPy (and the rest) for the jobs after the second"


def test_exit_status_and_errors_are_those_of_a_process_of_its_own(job):
    proc, _ = job("exit3")
    assert proc.returncode == 3
    proc, _ = job("message")
    assert proc.returncode == 1 and proc.stderr.endswith("stopped: a message\n")
    proc, facts = job("raise")
    assert facts["warm"]
    assert proc.returncode == 1
    assert "Traceback (most recent call last)" in proc.stderr and proc.stderr.endswith("ValueError: boom\n")


def test_the_interpreters_options_are_the_workers(job):
    options = ("-X", "dev", "-W", "error::UserWarning")
    _, plain = job("ok")
    proc, dev = job("ok", options=options)
    _, own = job("ok", options=options, env_changes={warm.SWITCH: "0"})
    assert proc.returncode == 0, proc.stderr
    assert plain["warm"] and dev["warm"] and not own["warm"]
    assert dev["dev"] and "error::UserWarning" in dev["warnings"]
    assert (dev["dev"], dev["warnings"]) == (own["dev"], own["warnings"])
    assert not plain["dev"] and plain["warnings"] == []
    assert plain["ppid"] != dev["ppid"]


def test_the_interpreter_waits_for_the_jobs_threads_as_a_process_of_its_own_would(job):
    proc, facts = job("thread")
    assert facts["warm"] and proc.returncode == 0
    assert proc.stdout.splitlines()[-1] == "the thread's last word"


def test_the_job_reads_its_own_standard_input(job):
    proc, facts = job("stdin", input="from the pipe")
    assert facts["warm"] and proc.returncode == 0
    assert proc.stdout.splitlines()[1] == "FROM THE PIPE"


def test_switched_off_or_in_a_cluster_job_the_script_runs_in_its_own_process(job):
    for changes in ({warm.SWITCH: "0"}, {"SLURM_JOB_ID": "12345"}):
        proc, facts = job("ok", env_changes=changes)
        assert proc.returncode == 0
        assert not facts["warm"]
        assert facts["ppid"] == os.getpid(), "the script ran in the process this test started"


def test_another_environment_gets_another_worker(job):
    _, one = job("ok")
    _, other = job("ok", env_changes={"TAG": TAG + "-other"})
    assert one["warm"] and other["warm"]
    assert one["ppid"] != other["ppid"]


def test_an_edited_library_gets_a_new_worker(job, tmp_path):
    copy = tmp_path / "src"
    shutil.copytree(SRC / "squeal_delay", copy / "squeal_delay", ignore=shutil.ignore_patterns("__pycache__"))
    changes = {"PYTHONPATH": str(copy)}
    _, before = job("ok", env_changes=changes)
    edited = copy / "squeal_delay" / "errors.py"
    os.utime(edited, ns=(edited.stat().st_atime_ns, edited.stat().st_mtime_ns + 10**9))
    _, after = job("ok", env_changes=changes)
    assert before["warm"] and after["warm"]
    assert before["ppid"] != after["ppid"]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_to_the_job_ends_its_child(job, tmp_path, sig):
    pid_file = tmp_path / "pid"
    proc = subprocess.Popen(
        [sys.executable, str(job.script), "sleep", str(pid_file)],
        env=job.env,
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        # the job handles the signal even where this suite was started with it ignored (a shell's `&`)
        preexec_fn=lambda: signal.signal(sig, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 60
    while not (pid_file.exists() and pid_file.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    child = int(pid_file.read_text())
    assert child != proc.pid
    proc.send_signal(sig)
    proc.wait(timeout=30)
    assert gone(child)
    if sig == signal.SIGTERM:  # ended by the signal, as the child was
        assert proc.returncode == -signal.SIGTERM
    else:  # KeyboardInterrupt in the child
        assert proc.returncode != 0 and b"KeyboardInterrupt" in proc.stderr.read()


def test_a_job_process_killed_outright_takes_its_child_with_it(job, tmp_path):
    pid_file = tmp_path / "pid"
    proc = subprocess.Popen(
        [sys.executable, str(job.script), "sleep", str(pid_file)], env=job.env, cwd=tmp_path, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 60
    while not (pid_file.exists() and pid_file.read_text()) and time.monotonic() < deadline:
        time.sleep(0.05)
    child = int(pid_file.read_text())
    proc.kill()
    proc.wait(timeout=30)
    assert gone(child)


def test_a_signal_the_job_ignores_its_child_ignores_too(job, tmp_path):
    # as under a non-interactive shell's `&`, where SIGINT is ignored
    proc = subprocess.Popen(
        [sys.executable, str(job.script), "nap"],
        env=job.env,
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN),
    )
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert json.loads(out.splitlines()[0])["warm"]


def test_a_job_whose_working_directory_is_gone_runs_in_its_own_process(job, tmp_path):
    script = tmp_path / "no_cwd.py"
    script.write_text(
        "from squeal_delay.pipeline import warm\nwarm.hand_over()\nprint('ran, warm:', warm._in_worker)\n"
    )
    gone_dir = tmp_path / "gone"
    gone_dir.mkdir()
    proc = subprocess.run(
        [sys.executable, str(script)],
        env=job.env,
        cwd=gone_dir,
        preexec_fn=lambda: os.rmdir(gone_dir),  # after the child's chdir: it starts in a removed folder
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "ran, warm: False\n"
