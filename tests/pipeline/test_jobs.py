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
