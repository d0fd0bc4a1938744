"""Damaged outputs are recognised from their structure: files written by pyarrow, numpy, matplotlib and json
(not by our writer) pass whole and fail cut short."""

import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from squeal_delay.pipeline.integrity import damage, damaged_files


def whole_files(d):
    pq.write_table(pa.table({"t_s": np.arange(5000) / 1e4, "x_m": np.sin(np.arange(5000.0))}), d / "run.parquet")
    np.save(d / "chart.npy", np.arange(12, dtype=np.int16).reshape(3, 4))
    fig, ax = plt.subplots()
    ax.plot([0, 1], [1, 0])
    fig.savefig(d / "fig.png")
    fig.savefig(d / "fig.svg")
    plt.close(fig)
    (d / "axes.json").write_text(json.dumps({"tau_s": list(np.linspace(0, 1, 50))}))
    (d / "nb.ipynb").write_text(json.dumps({"cells": [], "nbformat": 4}))
    (d / "table.csv").write_text("a,b\n1,2\n3,4\n")
    return sorted(p for p in d.iterdir())


def test_whole_files_pass(tmp_path):
    for path in whole_files(tmp_path):
        assert damage(path) is None, path


@pytest.mark.parametrize("keep", [0.5, 0.99])
def test_files_cut_short_are_damaged(tmp_path, keep):
    for path in whole_files(tmp_path):
        data = path.read_bytes()
        path.write_bytes(data[: int(len(data) * keep)])
        assert damage(path) is not None, path


def test_an_npy_with_a_byte_too_many_is_damaged(tmp_path):
    np.save(tmp_path / "a.npy", np.zeros(10))
    with open(tmp_path / "a.npy", "ab") as handle:
        handle.write(b"\0")
    assert "declares 80 bytes" in damage(tmp_path / "a.npy")


def test_an_empty_file_is_damaged_and_an_unknown_kind_is_not_checked(tmp_path):
    (tmp_path / "a.parquet").write_bytes(b"")
    (tmp_path / "a.html").write_bytes(b"<p")
    assert damage(tmp_path / "a.parquet") == "the file is empty"
    assert damage(tmp_path / "a.html") is None


def test_the_walk_skips_logs_and_hidden_temporaries(tmp_path):
    for folder in ("logs", "tables"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "cut.csv").write_text("a,b\n1,")
    (tmp_path / "tables" / ".run.parquet.123.tmp.parquet").write_bytes(b"PAR1")
    assert [(p.relative_to(tmp_path).as_posix(), bool(m)) for p, m in damaged_files(tmp_path)] == [
        ("tables/cut.csv", True)
    ]


def test_a_folder_named_as_an_output_is_found(tmp_path):
    (tmp_path / "tables" / "table1_stability.csv").mkdir(parents=True)
    (tmp_path / "tables" / "subfolder").mkdir()
    found = [(p.relative_to(tmp_path).as_posix(), m) for p, m in damaged_files(tmp_path)]
    assert found == [("tables/table1_stability.csv", "a folder where the pipeline writes a file")]
