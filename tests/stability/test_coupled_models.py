"""What the pipeline computes per model of the models sheet, against closed forms: the undamped Hoffmann-type
model flutters at mu* = ((k11 - k22)^2 + 4 k12^2) / (4 k12 k_f), where its two modes merge into one whose shape
solves the row without friction."""

import math

import numpy as np
import pytest

from squeal_delay.model.sheet import read_model_sheet
from squeal_delay.stability.coupled_models import TABLE_COLUMNS, cea_picture, table_row

UNDAMPED = """\
dof_names: [tangential, normal]
mass_kg: [[1.0, 0.0], [0.0, 1.0]]
damping_N_s_per_m: [[0.0, 0.0], [0.0, 0.0]]
stiffness_N_per_m: [[1.0e+7, 2.0e+6], [2.0e+6, 1.3e+7]]
friction: {coupling_N_per_m: [[0.0, 1.0e+7], [0.0, 0.0]], coefficient: 0.2, delayed_fraction: 0.5}
"""


@pytest.fixture
def sheet_model(tmp_path):
    (tmp_path / "m.yaml").write_text(UNDAMPED)
    (tmp_path / "s.tsv").write_text(
        "model\tfile\ttau_max_s\tfriction_from\tfriction_to\tcea_delays_s\n"
        f"h\t{tmp_path / 'm.yaml'}\t0.002\t0\t0.6\t1e-4, 3e-4\n"
    )
    return read_model_sheet(tmp_path / "s.tsv")[0]


def test_the_cea_picture_finds_the_closed_form_flutter_and_its_merged_mode(sheet_model):
    table, summary = cea_picture(sheet_model, points=31, delayed_points=5, count=3)
    assert summary["flutter_coefficient"] == pytest.approx((3.0e6**2 + 4 * 2.0e6**2) / (4 * 2.0e6 * 1.0e7), rel=1e-10)
    # merged at omega^2 = (k11 + k22) / 2; shape from the second row, k12 v1 + (k22 - omega^2) v2 = 0
    assert abs(summary["flutter_root"]["imag"]) == pytest.approx(math.sqrt(1.15e7), rel=1e-6)
    mode = summary["flutter_mode"]
    assert mode["tangential"]["participation"] == pytest.approx(0.36, abs=1e-5)
    assert mode["normal"]["participation"] == pytest.approx(0.64, abs=1e-5)
    assert summary["delays_s"] == [0.0, 1e-4, 3e-4]
    # 31 coefficients at tau = 0 and 5 at each delay, three ranks each
    assert len(table["rank"]) == 3 * (31 + 2 * 5)
    zero = table["delay_s"] == 0.0
    assert np.all(np.isnan(table["real_1_s"][zero & (table["rank"] == 3)]))  # only two roots with Im s >= 0


def test_a_row_of_the_summary_names_the_modes_that_merge(sheet_model):
    _, cea = cea_picture(sheet_model, points=11, delayed_points=2, count=2)
    stability = {
        "dof": 2,
        "unstable_at_zero_delay": 0,
        "delay_independent": False,
        "delay_margin_s": 1e-5,
        "onset_freq_hz": 500.0,
        "onset_mode": {"tangential": {"participation": 0.7}, "normal": {"participation": 0.3}},
    }
    row = table_row(sheet_model, stability, cea)
    assert list(row) == list(TABLE_COLUMNS)
    assert row["flutter_dofs"] == "normal tangential" and row["onset_dof"] == "tangential"
    assert row["friction_coefficient"] == 0.2 and row["delayed_fraction"] == 0.5
