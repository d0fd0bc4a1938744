"""A rule's job as its script runs it: the log, and the record of the values each CSV output was made with.

Every rule script is ``with job(snakemake): ...``. Inside, stdout and stderr go to the rule's log; when the block
succeeds, each CSV output whose rule declares a companion ``<name>.csv.json`` (``records(...)`` in
``workflow/rules/common.smk``) gets its record: the rule, its wildcards and every value of its spec, with all
digits. A Parquet output keeps its record in its own metadata (:func:`squeal_delay.io.write_columns`); both are
read back by :func:`squeal_delay.io.read_metadata`.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import errno
import sys
from collections.abc import Mapping
from pathlib import PurePath

from squeal_delay.io import companion_json, redirect_output, write_json

__all__ = ["job", "made_with", "plain"]

#: The errors of a file that cannot be written, reported as one line: permission, read-only or immutable, full disk
#: or quota.
_CANNOT_WRITE = {errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOSPC, errno.EDQUOT}


def plain(value):
    """``value`` as JSON-ready data: a dataclass as the mapping of its fields, a mapping with text keys, a sequence
    as a list, a path as text, a NumPy scalar as its Python value; recursively."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        items = [plain(v) for v in value]
        return sorted(items, key=repr) if isinstance(value, (set, frozenset)) else items
    if isinstance(value, PurePath):
        return value.as_posix()
    if isinstance(value, enum.Enum):
        return plain(value.value)
    if hasattr(value, "tolist") and getattr(value, "ndim", 0) > 0:  # an array, as nested lists
        return value.tolist()
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    return value


def made_with(rule: str, wildcards: Mapping, specs: Mapping) -> dict:
    """The record of a job's output: its ``rule``, ``wildcards`` and the ``parameters`` of its spec (every field of
    each spec, without the library's hash, which changes with any edit of the library and is not a value)."""
    return {
        "rule": rule,
        "wildcards": {str(k): str(v) for k, v in wildcards.items()},
        "parameters": plain({k: v for k, v in specs.items() if k != "library"}),
    }


@contextlib.contextmanager
def job(snakemake):
    """Run a rule script's block: its output to the rule's log, then the records of its CSV outputs.

    Parameters
    ----------
    snakemake : snakemake.script.Snakemake
        The object Snakemake hands a rule script (``log``, ``output``, ``params``, ``wildcards``, ``rule``).
    """
    try:
        with redirect_output(snakemake.log[0]) as log:
            yield log
            outputs = [str(p) for p in snakemake.output]
            specs = getattr(snakemake.params, "specs", None) or {}
            for path in outputs:
                if path.endswith(".csv") and str(companion_json(path)) in outputs:
                    rows = made_with(snakemake.rule, dict(snakemake.wildcards.items()), specs)
                    write_json(companion_json(path), rows)
    except OSError as err:
        if err.errno not in _CANNOT_WRITE:
            raise
        # the log holds the traceback; the console gets one line naming the file and the cause
        where = err.filename or "an output"
        sys.stderr.write(f"rule {snakemake.rule}: cannot write {where}: {err.strerror or err}\n")
        raise SystemExit(1) from None
