"""The tab-separated sheets: rows end at \\n or \\r\\n only, and a run name must fit the results layout."""

import pytest

from squeal_delay.errors import ModeSheetError
from squeal_delay.sheets import run_name_problem
from squeal_delay.stability.modesheet import read_mode_sheet

HEADER = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\tlabel\n"


@pytest.mark.parametrize("breaker", ["\u2028", "\u0085", "\u2029", "\x1c"])
def test_a_unicode_line_break_inside_a_label_is_text_not_a_new_row(tmp_path, breaker):
    path = tmp_path / "modes.tsv"
    path.write_text(
        HEADER + f"disc\t1500\t0.005\t3e7\tinner{breaker}pad\r\nhat\t1800\t0.005\t3e7\t\n", encoding="utf-8"
    )
    if breaker == "\x1c":  # a control character, which the label's schema refuses, at the row it is on
        with pytest.raises(ModeSheetError, match=r"row 1 \(line 2\), column 'label'"):
            read_mode_sheet(path)
        return
    sheet = read_mode_sheet(path)
    assert sheet.names == ("disc", "hat")
    assert sheet.labels[0] == f"inner{breaker}pad"


@pytest.mark.parametrize(
    "name, problem",
    [
        ("propensity.csv", "ends in .csv"),
        ("events.CSV", "ends in .csv"),
        ("a" * 100, "'a' repeated 100 times"),
        ("m" + "0" * 20, "'0' repeated 20 times"),
        ("disc_1800", None),
        ("m" + "0" * 19, None),  # Snakemake's detector needs 20 repeats
        ("v1.2", None),
    ],
)
def test_a_run_name_must_fit_the_layout(name, problem):
    found = run_name_problem(name)
    assert (found is None) if problem is None else (problem in found)


def test_a_mode_named_like_a_file_is_refused_at_its_row(tmp_path):
    path = tmp_path / "modes.tsv"
    path.write_text(HEADER + "disc\t1500\t0.005\t3e7\t\npropensity.csv\t1800\t0.005\t3e7\t\n")
    with pytest.raises(ModeSheetError, match=r"row 2 \(line 3\), column 'mode': 'propensity.csv' ends in .csv"):
        read_mode_sheet(path)
