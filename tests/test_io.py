"""Deterministic formatting and atomic writing."""

import json
import os

import numpy as np
import pytest

from squeal_delay.io import csv_text, format_value, json_text, write_text


def test_floats_round_trip_at_full_precision():
    for x in (0.1, 1 / 3, 2.0**-1074, 1.7976931348623157e308, -1.5710244253973892e-06):
        assert float(format_value(x)) == x
    assert format_value(float("inf")) == "inf" and format_value(None) == ""
    assert format_value(np.float64(0.25)) == "0.25" and format_value(np.int64(3)) == "3"
    assert format_value(True) == "true" and format_value('a,"b"') == '"a,""b"""'


def test_csv_text_layout():
    assert csv_text(["a", "b"], [{"a": 1, "b": 0.5}, {"a": 2}]) == "a,b\n1,0.5\n2,\n"


def test_json_is_strict_and_sorted():
    text = json_text({"b": float("-inf"), "a": [1.5]})
    assert json.loads(text) == {"a": [1.5], "b": "-inf"}
    assert text.index('"a"') < text.index('"b"')


def test_failed_write_leaves_nothing(tmp_path):
    target = tmp_path / "out.txt"
    with pytest.raises(TypeError):
        write_text(target, 123)  # not text: fails while writing
    assert list(tmp_path.iterdir()) == []


def test_written_files_get_the_usual_permissions(tmp_path):
    old = os.umask(0o022)
    try:
        write_text(tmp_path / "out.txt", "ok\n")
    finally:
        os.umask(old)
    assert (tmp_path / "out.txt").read_text() == "ok\n"
    assert (tmp_path / "out.txt").stat().st_mode & 0o777 == 0o644
