"""Snakemake dry runs in one process, as ``snakemake --cores 1 -n --nolock ARGS`` runs them (the command line's own
parser and API call), for the tests that start many: a process each costs its interpreter and imports, about 3 s
on 2 cores, one process all of them about 0.2 s each. Reads a JSON list of argument lists on stdin, runs each in
the working directory, and prints a JSON list of {"ok": the dry run succeeded, "text": what it printed}."""

import contextlib
import io
import json
import sys

from snakemake.cli import args_to_api, parse_args


def dry_run(args: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stderr(out), contextlib.redirect_stdout(out):
        try:
            parser, parsed = parse_args(["--cores", "1", "-n", "--nolock", *args])
            ok = bool(args_to_api(parsed, parser))
        except SystemExit as stop:
            ok = stop.code in (0, None)
    return {"ok": ok, "text": out.getvalue()}


if __name__ == "__main__":
    print(json.dumps([dry_run(args) for args in json.load(sys.stdin)]))
