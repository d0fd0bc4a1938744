"""The comparison with the printed Table 1 (Sec. 3.1)."""

from pathlib import Path

import pytest

from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.pipeline.paper import (
    compare_rekasius_pairs,
    compare_table1,
    printed_match,
    read_rekasius_pairs,
    read_table1,
)
from squeal_delay.stability.direct import analyse

DATA = Path(__file__).resolve().parents[2] / "data" / "paper"


@pytest.mark.parametrize(
    "value, printed, expected",
    [
        (0.00029136, "0.000291", "rounded"),
        (0.00081600, "0.00081", "truncated"),  # 0.000816 rounds to 0.00082
        (0.00081600, "0.00082", "rounded"),
        (0.0020207, "0.0020", "rounded"),
        (-0.0053568, "-0.0053", "truncated"),
        (-1.57102e-6, "-1.57e-6", "rounded"),
        (1734.78045, "1734.78", "rounded"),
        (1734.8, "1734.78", "no"),
        (10899.947041432297, "10899.94704", "rounded"),
    ],
)
def test_printed_match(value, printed, expected):
    assert printed_match(value, printed) == expected


def test_printed_table_reads_as_transcribed():
    rows = read_table1(DATA / "table1.csv")
    assert [r.tau_s for r in rows] == [
        "0.000291",
        "0.00081",
        "0.00086",
        "0.00144",
        "0.00163",
        "0.0020",
        "0.00245",
        "0.00327",
        "",
    ]
    assert rows[-1].unstable_count == "0"


def test_comparison_finds_the_omissions_and_the_wrong_counts():
    rows = compare_table1(analyse(PAPER_MODE, 0.0035), read_table1(DATA / "table1.csv"))
    assert len(rows) == 10
    omitted = [r for r in rows if r["status"] == "omitted_by_paper"]
    # the two destabilizing crossings between the printed 0.00245 s and 0.00327 s rows
    assert len(omitted) == 2 and all(0.00245 < r["tau_s"] < 0.00327 and r["root_tendency"] == 1 for r in omitted)
    last = rows[-1]
    assert last["paper_row"] == 8 and last["status"] == "differs"
    assert last["unstable_before_match"] == "no" and last["unstable_after_match"] == "no"
    assert (last["unstable_before"], last["unstable_after"]) == (6, 4)
    agreeing = [r for r in rows if r["status"] in ("agrees", "agrees_if_truncated")]
    assert [r["paper_row"] for r in agreeing] == [1, 2, 3, 4, 5, 6, 7]
    assert all(r["root_tendency_match"] == "yes" for r in agreeing)


def test_rekasius_pairs_match_to_the_printed_digits():
    rows = compare_rekasius_pairs(analyse(PAPER_MODE, 0.0035), read_rekasius_pairs(DATA / "rekasius_pairs.csv"))
    assert [(r["omega_match"], r["rekasius_T_match"]) for r in rows] == [("rounded", "rounded")] * 2


def test_bad_transcription_file_is_named(tmp_path):
    bad = tmp_path / "t.csv"
    bad.write_text("row,tau\n1,0.1\n")
    with pytest.raises(ValueError, match="t.csv"):
        read_table1(bad)
    with pytest.raises(ValueError, match="not found"):
        read_table1(tmp_path / "missing.csv")
