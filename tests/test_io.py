"""Deterministic formatting and atomic writing."""

import json
import os

import numpy as np
import pandas as pd
import pytest

from squeal_delay.io import csv_text, format_value, json_text, write_columns, write_text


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


# --- Parquet columns as numpy without pandas -----------------------------------------------------------------


def _arrow_cases():
    import pyarrow as pa

    rng = np.random.default_rng(7)
    floats = pa.array(rng.normal(size=37))
    yield "float64", floats
    yield "float32", pa.array(rng.normal(size=11).astype(np.float32))
    yield "int64 sliced", pa.array(np.arange(-20, 20, dtype=np.int64)).slice(3, 29)
    yield "int32", pa.array(np.arange(9, dtype=np.int32))
    yield "uint16", pa.array(np.arange(9, dtype=np.uint16))
    yield "bool sliced at bit 5", pa.array(rng.random(53) > 0.5).slice(5, 40)
    yield "strings sliced", pa.array(["bounded", "", "µm ≥ 1", "not settled", "x,y"] * 3).slice(2, 9)
    yield "two chunks", pa.chunked_array([floats.slice(0, 10), floats.slice(10, 20)])
    yield "empty floats", pa.array(np.empty(0))
    yield "empty strings", pa.array([], type=pa.string())
    yield "floats with a null (pyarrow's path)", pa.array([1.0, None, 3.0])
    yield "strings with a null (pyarrow's path)", pa.array(["a", None])


@pytest.mark.parametrize("name", [name for name, _ in _arrow_cases()])
def test_arrow_columns_read_as_pyarrow_converts_them(name):
    from squeal_delay.io import arrow_to_numpy

    column = dict(_arrow_cases())[name]
    expected = column.to_numpy(zero_copy_only=False)
    got = arrow_to_numpy(column)
    assert got.dtype == expected.dtype and got.shape == expected.shape
    if got.dtype == object:
        assert [None if v is None else v for v in got] == list(expected)
    else:
        np.testing.assert_array_equal(got, expected)


_NUMPY_CASES = {
    "float64 with nan and inf": np.array([1.5, np.nan, np.inf, -0.0]),
    "float32": np.arange(4, dtype=np.float32),
    "int64": np.arange(-3, 3),
    "uint8": np.arange(3, dtype=np.uint8),
    "a strided view": np.arange(10.0)[::3],
    "bool": np.array([True, False, True] * 5),
    "unicode": np.array(["bounded", "µm", "", "x,y"]),
    "object strings": np.array(["stable orbit", "no orbit"], dtype=object),
    "object with None (pyarrow's path)": np.array(["a", None], dtype=object),
    "empty": np.empty(0),
}


@pytest.mark.parametrize("name", list(_NUMPY_CASES))
def test_numpy_columns_become_the_arrays_pyarrow_makes(name):
    """Compared through the Parquet bytes each array writes, which also holds NaN (never equal to itself)."""
    import io as bytes_io

    import pyarrow as pa
    import pyarrow.parquet as pq

    from squeal_delay.io import numpy_to_arrow

    a = _NUMPY_CASES[name]
    ours, theirs = numpy_to_arrow(a), pa.array(a if a.dtype != object else a.tolist())
    assert ours.type == theirs.type and len(ours) == len(theirs)
    written = []
    for arr in (ours, theirs):
        buf = bytes_io.BytesIO()
        pq.write_table(pa.table({"c": arr}), buf, compression="zstd")
        written.append(buf.getvalue())
    assert written[0] == written[1]


def test_writing_and_reading_a_parquet_table_does_not_import_pandas(tmp_path):
    """A job that passes a table on, or reads one to draw it, need not pay pandas' import (0.4 s)."""
    import subprocess
    import sys

    path = tmp_path / "t.parquet"
    code = (
        "import sys, numpy as np; from squeal_delay.io import read_columns, write_columns; "
        f"write_columns({str(path)!r}, {{'cell': np.arange(5), 'status': np.array(list('abcde')), "
        "'ok': np.ones(5, bool), 'x': np.full(5, np.nan)}); "
        f"c = read_columns({str(path)!r}); assert list(c['status']) == list('abcde') and c['ok'].all(), c; "
        "print('pandas' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


# --- CSV tables as pandas types them, without pandas -----------------------------------------------------------


def test_csv_tables_read_as_pandas_reads_them(tmp_path):
    """Every column type the pipeline writes (csv_text and write_columns), compared with pandas.read_csv."""
    import pandas as pd

    from squeal_delay.io import read_csv_columns

    rows = [
        {"n": 1, "x": 0.1, "flag": True, "label": "a,b", "maybe": 1.5, "word": "bounded", "gap": None},
        {"n": -2, "x": float("nan"), "flag": False, "label": 'say "hi"', "maybe": None, "word": "nan", "gap": None},
        {"n": 3, "x": float("inf"), "flag": True, "label": "µm", "maybe": 2.0, "word": "", "gap": None},
    ]
    path = write_text(tmp_path / "t.csv", csv_text(["n", "x", "flag", "label", "maybe", "word", "gap"], rows))
    written = tmp_path / "w.csv"
    write_columns(written, {"i": np.arange(4), "f": np.array([1e-300, -0.0, 3.25, 1e300]), "s": np.array(list("abcd"))})
    for p, text in ((path, ("label", "word")), (path, ()), (written, ())):
        got = read_csv_columns(p, text_columns=text)
        ref = pd.read_csv(p, dtype={c: str for c in text}, keep_default_na=not text) if text else pd.read_csv(p)
        assert list(got) == list(ref.columns)
        for name in ref.columns:
            expected = ref[name].to_numpy()
            if text and name not in text:  # keep_default_na=False spoils pandas' own typing of the others
                continue
            assert got[name].dtype == expected.dtype, name
            if expected.dtype.kind == "f":
                np.testing.assert_array_equal(got[name], expected)
            else:
                assert [str(v) for v in got[name]] == [str(v) for v in expected], name


def test_a_csv_row_of_the_wrong_length_names_the_file_and_line(tmp_path):
    from squeal_delay.io import read_csv_columns

    path = write_text(tmp_path / "bad.csv", "a,b\n1,2\n3\n")
    with pytest.raises(ValueError, match=r"bad.csv: line 3 has 1 fields, the header 2"):
        read_csv_columns(path)


def test_a_short_write_names_the_file_and_the_likely_cause(tmp_path):
    """numpy's "1000000 requested and 524224 written" (a full disk) names neither file nor cause: atomic writes
    re-raise it naming the file they were writing, and leave nothing behind."""
    from squeal_delay.io import atomic_path

    target = tmp_path / "run.npy"
    with pytest.raises(OSError) as caught:
        with atomic_path(target) as tmp:
            tmp.write_bytes(b"partial")
            raise OSError("1000000 requested and 524224 written")
    assert caught.value.filename == str(target) and "is the disk full?" in caught.value.strerror
    assert list(tmp_path.iterdir()) == []


def test_output_and_input_problems_name_what_is_wrong(tmp_path):
    from squeal_delay.io import input_file_problem, output_file_problem

    (tmp_path / "loop.csv").symlink_to("loop.csv")
    (tmp_path / "a_file").write_text("x")
    assert "symlink loop" in output_file_problem(tmp_path / "loop.csv")
    assert "symlink loop" in input_file_problem(tmp_path / "loop.csv")
    assert output_file_problem(tmp_path / "a_file" / "o.csv") == f"{tmp_path / 'a_file'} is a file, not a folder"
    assert "does not exist" in output_file_problem(tmp_path / "no" / "o.csv")
    assert output_file_problem(tmp_path) == "is a folder; give a file name"
    assert output_file_problem(tmp_path / "o.csv") is None


@pytest.mark.slow
def test_a_long_csv_is_written_without_a_copy_of_every_column(tmp_path):
    """A frame per chunk: the peak traced memory is one chunk's text, under 75% of the columns' size (a frame of
    the whole run copied every column at once, and a 9e6-step simulate --out ran out of memory there)."""
    import tracemalloc

    n = 100_000
    columns = {name: np.linspace(k, k + 1, n) for k, name in enumerate(("t_s", "x_m", "v_m_s", "a_m_s2"))}
    size = sum(a.nbytes for a in columns.values())
    write_columns(tmp_path / "warm.csv", {k: a[:10] for k, a in columns.items()})  # pandas' first-call caches
    tracemalloc.start()
    try:
        write_columns(tmp_path / "run.csv", columns, chunk_rows=n // 50)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 0.75 * size, f"{peak / 1e6:.1f} MB traced for {size / 1e6:.0f} MB of columns"
    back = pd.read_csv(tmp_path / "run.csv")
    assert np.array_equal(back["a_m_s2"].to_numpy(), columns["a_m_s2"])


def test_a_failed_write_removes_the_folders_it_made_and_only_those(tmp_path):
    """``sweep --results-dir out`` interrupted left an empty ``out/sweeps`` behind."""
    from squeal_delay.io import atomic_path

    (tmp_path / "kept").mkdir()
    with pytest.raises(RuntimeError), atomic_path(tmp_path / "kept" / "new" / "deeper" / "t.csv") as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert [p.name for p in tmp_path.rglob("*")] == ["kept"]
    with atomic_path(tmp_path / "kept" / "new" / "t.csv") as tmp:
        tmp.write_text("whole")
    assert (tmp_path / "kept" / "new" / "t.csv").read_text() == "whole"
