"""Snakemake runs, real ones, in one long-lived process per test module, as ``snakemake --cores 1 ARGS`` runs them
(the command line's own parser and API call, in the folder given): a process each costs its interpreter and
Snakemake's imports, about 1.5 s of the 3-5 s of a small build on 2 cores.

:class:`SnakemakeRuns` starts the process (this file run as a script) and sends it one run at a time; the jobs are
the processes Snakemake starts for them, as from the command line. Everything the run prints, the main process's
log and its jobs' output alike (file descriptors 1 and 2), comes back as the result's ``stderr``; ``returncode`` is
the command line's (0 or 1). The tests that are about the process itself (its exit status on a bad config, its
signals) still start ``snakemake``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Run:
    """What a run returned: its exit status and everything it printed (``stdout`` is empty)."""

    returncode: int
    stderr: str
    stdout: str = ""


class SnakemakeRuns:
    """A process that runs Snakemake, one run at a time; :meth:`close` (or the end of the test run) stops it."""

    def __init__(self) -> None:
        self._proc = subprocess.Popen(
            [sys.executable, __file__],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )

    def run(self, cwd: Path, *args: str, env: dict[str, str] | None = None) -> Run:
        """``snakemake --cores 1 ARGS`` in ``cwd``, with the environment variables ``env`` set for the run."""
        request = {"cwd": str(cwd), "args": ["--cores", "1", *args], "env": env or {}}
        self._proc.stdin.write(json.dumps(request) + "\n")
        self._proc.stdin.flush()
        line = self._proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the Snakemake process stopped (exit status {self._proc.wait()})")
        reply = json.loads(line)
        return Run(reply["returncode"], reply["text"])

    def close(self) -> None:
        if self._proc.poll() is None:
            self._proc.stdin.close()
            self._proc.wait(timeout=60)


def _serve() -> None:
    from snakemake.cli import args_to_api, parse_args

    reply = os.fdopen(os.dup(1), "w")  # the replies' channel; fds 1 and 2 are each run's output, else stderr
    os.dup2(2, 1)
    stderr = os.dup(2)
    for line in sys.stdin:
        request = json.loads(line)
        with tempfile.TemporaryFile("w+") as out:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(out.fileno(), 1)
            os.dup2(out.fileno(), 2)
            before = {k: os.environ.get(k) for k in request["env"]}
            os.environ.update(request["env"])  # what the run's jobs start with
            try:
                os.chdir(request["cwd"])
                parser, parsed = parse_args(request["args"])
                status = 0 if args_to_api(parsed, parser) else 1
            except SystemExit as stop:
                status = 0 if stop.code in (0, None) else 1
            except BaseException:  # what the command line would print before it exited 1
                import traceback

                traceback.print_exc()
                status = 1
            finally:
                for k, v in before.items():
                    if v is None:
                        os.environ.pop(k, None)
                    else:
                        os.environ[k] = v
                sys.stdout.flush()
                sys.stderr.flush()
                os.dup2(stderr, 1)
                os.dup2(stderr, 2)
            out.seek(0)
            text = out.read()
        reply.write(json.dumps({"returncode": status, "text": text}) + "\n")
        reply.flush()


if __name__ == "__main__":
    _serve()
