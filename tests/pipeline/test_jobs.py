"""A job's record of the values its outputs were made with."""

import math
from dataclasses import dataclass
from pathlib import Path

from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.pipeline.jobs import made_with, plain


@dataclass(frozen=True)
class Inner:
    delay_s: float
    path: Path


@dataclass(frozen=True)
class Outer:
    inner: Inner
    delays_s: tuple


def test_plain_turns_nested_specs_into_json_ready_data():
    value = Outer(Inner(0.00029123456, Path("data/x.csv")), (0.1, math.inf))
    assert plain(value) == {"inner": {"delay_s": 0.00029123456, "path": "data/x.csv"}, "delays_s": [0.1, math.inf]}


def test_the_record_holds_the_rule_wildcards_and_every_field_but_the_library_hash():
    record = made_with("mode_stability", {"mode": "disc_1800"}, {"mode": PAPER_MODE, "library": "0123abcd"})
    assert record == {
        "rule": "mode_stability",
        "wildcards": {"mode": "disc_1800"},
        "parameters": {"mode": {"natural_frequency_hz": 1500.0, "damping_ratio": 0.005, "coupling_per_s2": 3e7}},
    }


def test_a_job_that_cannot_write_says_so_in_one_line_and_logs_the_traceback(tmp_path, capsys):
    """An output folder made immutable (or a full disk) during a build: the console gets the rule, the file and the
    cause; the traceback goes to the rule's log only; the job fails (exit 1)."""
    import errno
    import os
    from types import SimpleNamespace

    import pytest

    from squeal_delay.pipeline.jobs import job

    log = tmp_path / "logs" / "table.log"
    fake = SimpleNamespace(log=[str(log)], output=[], params=SimpleNamespace(), wildcards={}, rule="stability_table")
    with pytest.raises(SystemExit) as stop, job(fake):
        raise PermissionError(errno.EPERM, os.strerror(errno.EPERM), "results/tables/.t.partial.csv")
    assert stop.value.code == 1
    err = capsys.readouterr().err
    assert err == "rule stability_table: cannot write results/tables/.t.partial.csv: Operation not permitted\n"
    assert "Traceback" in log.read_text() and "PermissionError" in log.read_text()
    with pytest.raises(ValueError), job(fake):  # anything else is a programming error: its traceback stays
        raise ValueError("a bug")
