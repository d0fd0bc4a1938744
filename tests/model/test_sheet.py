"""The models sheet: the bundled sheet reads, and a sheet's own values (delays, ranges) come through as written."""

from pathlib import Path

import pytest

from squeal_delay.errors import ModelSheetError
from squeal_delay.model.sheet import read_model_sheet

HEADER = "model\tfile\ttau_max_s\tfriction_from\tfriction_to\tcea_delays_s\tlabel\n"
ROOT = Path(__file__).resolve().parents[2]
HOFFMANN = str(ROOT / "config" / "coupled" / "hoffmann_2dof.yaml")


def test_the_bundled_sheet_names_the_three_bundled_models(monkeypatch):
    monkeypatch.chdir(ROOT)  # its paths are relative to the working directory, as the pipeline runs
    models = read_model_sheet("config/coupled/models.tsv")
    assert [m.name for m in models] == ["paper_mode", "hoffmann_2dof", "disc_4dof"]
    assert [m.file.model.dof for m in models] == [1, 2, 4]
    assert all(m.file.friction is not None for m in models)


def test_the_delays_default_to_a_quarter_of_the_range(tmp_path):
    sheet = tmp_path / "s.tsv"
    sheet.write_text(HEADER + f"a\t{HOFFMANN}\t0.002\t0\t0.6\t\t\nb\t{HOFFMANN}\t0.002\t0.1\t0.5\t1e-4,3e-4\tmine\n")
    a, b = read_model_sheet(sheet)
    assert a.cea_delays_s == (0.0005,) and b.cea_delays_s == (1e-4, 3e-4)
    assert (b.friction_from, b.friction_to, b.label) == (0.1, 0.5, "mine")
    assert b.file.coefficient == 0.3


@pytest.mark.parametrize(
    "cell, named",
    [("0", "0 is not a delay"), ("1e-4,1e-4", "given twice"), ("1e-4,2e-4,3e-4,4e-4,5e-4", "5 delays")],
)
def test_bad_delays_are_named_by_row_and_column(tmp_path, cell, named):
    sheet = tmp_path / "s.tsv"
    sheet.write_text(HEADER + f"a\t{HOFFMANN}\t0.002\t0\t0.6\t{cell}\t\n")
    with pytest.raises(ModelSheetError, match="row 1 \\(model 'a'\\), column 'cea_delays_s'") as err:
        read_model_sheet(sheet)
    assert named in str(err.value)


def test_a_change_in_a_model_file_changes_its_jobs_parameters(tmp_path):
    """A job's params carry the model's values (a digest), so a changed matrix file reruns its jobs."""
    model = tmp_path / "m.yaml"
    sheet = tmp_path / "s.tsv"
    sheet.write_text(HEADER + f"a\t{model}\t0.002\t0\t0.6\t\t\n")
    base = open(HOFFMANN).read()
    model.write_text(base)
    before = repr(read_model_sheet(sheet)[0])
    model.write_text(base.replace("[2.0e+6, 1.3e+7]", "[2.0e+6, 1.4e+7]"))
    assert repr(read_model_sheet(sheet)[0]) != before
