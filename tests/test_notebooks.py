"""Normalized notebooks carry no times, durations or paths; the report page fetches nothing."""

import re

import nbformat
from nbformat.v4 import new_code_cell, new_notebook

from squeal_delay.notebooks import build_report, normalize_notebook


def executed_like_papermill():
    nb = new_notebook(cells=[new_code_cell("1 + 1"), new_code_cell("print('x')")])
    nb.metadata["papermill"] = {
        "start_time": "2026-01-01T00:00:00",
        "end_time": "2026-01-01T00:00:05",
        "duration": 5.0,
        "input_path": "/home/a/nb.ipynb",
        "output_path": "/tmp/o.ipynb",
        "parameters": {"x": 1},
    }
    for cell in nb.cells:
        cell.metadata["execution"] = {"iopub.execute_input": "2026-01-01T00:00:01"}
        cell.metadata["papermill"] = {
            "start_time": "t",
            "end_time": "t",
            "duration": 0.1,
            "status": "completed",
            "exception": False,
        }
    return nb


def test_normalize_removes_times_and_paths():
    nb = normalize_notebook(executed_like_papermill())
    text = nbformat.writes(nb)
    assert "2026-01-01" not in text and "/home/a" not in text and "duration" not in text
    assert nb.metadata["papermill"] == {"parameters": {"x": 1}}
    assert [c["id"] for c in nb.cells] == ["cell-000", "cell-001"]


def test_report_is_self_contained(tmp_path):
    nb = new_notebook(cells=[nbformat.v4.new_markdown_cell("# Title\n\nSome $x^2$ text.")])
    path = tmp_path / "a.ipynb"
    nbformat.write(nb, path)
    out = tmp_path / "report.html"
    build_report([path], out, "T", {"mode": {"natural_frequency_hz": 1500.0}})
    html = out.read_text()
    assert "<h1" in html and "natural_frequency_hz" in html
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)
    assert "<script" not in html
