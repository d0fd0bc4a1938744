"""``squeal-delay`` command lines in one process, as the command runs them (:func:`squeal_delay.cli.main.main`), for
the tests that start many: a process each costs its interpreter and imports, one process all of them a few
milliseconds each. Reads a JSON list of [arguments, working folder] on stdin, runs each in its folder, and prints
a JSON list of {"code": the exit status, "stdout", "stderr"}."""

import contextlib
import io
import json
import os
import subprocess
import sys

from squeal_delay.cli.main import main


def cli_run(args: list[str], cwd: str) -> dict:
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(args)
            except SystemExit as stop:
                code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    finally:
        os.chdir(here)
    return {"code": code, "stdout": out.getvalue(), "stderr": err.getvalue()}


def in_process(args, cwd) -> subprocess.CompletedProcess:
    """One command line in this process (:func:`cli_run`), as the process's result: for the tests where what the
    command does is the point, not that it starts (each module keeps a case through the real console script)."""
    args = [str(a) for a in args]
    result = cli_run(args, str(cwd))
    return subprocess.CompletedProcess(["squeal-delay", *args], result["code"], result["stdout"], result["stderr"])


if __name__ == "__main__":
    print(json.dumps([cli_run(args, cwd) for args, cwd in json.load(sys.stdin)]))
