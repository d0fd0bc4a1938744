"""The coupled models bundled under config/coupled/: each reads, and each shows what its comments say."""

from pathlib import Path

import numpy as np
import pytest

from squeal_delay.model.files import model_from_mapping
from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.stability.coupled import analyse_coupled
from squeal_delay.stability.coupled_spectrum import coupled_unstable_count
from squeal_delay.stability.direct import analyse
from squeal_delay.yamlfile import read_config_file

FOLDER = Path(__file__).resolve().parents[2] / "config" / "coupled"


def load(name, friction_only=False):
    path = FOLDER / name
    return model_from_mapping(read_config_file(path), path.parent, str(path), friction_only=friction_only)


def test_the_paper_mode_file_gives_table_1():
    result = analyse_coupled(load("paper_mode.yaml"), 0.0035)
    table = analyse(PAPER_MODE, 0.0035)
    assert [c.delay_s for c in result.crossings] == pytest.approx([c.delay_s for c in table.crossings], rel=1e-12)
    assert [c.unstable_after for c in result.crossings] == [c.unstable_after for c in table.crossings]


def test_the_hoffmann_file_flutters_where_its_comment_says_without_damping():
    from squeal_delay.model.coupled import FrictionModel
    from squeal_delay.stability.coupled_charts import flutter_coefficient

    parts = load("hoffmann_2dof.yaml", friction_only=True)
    undamped = FrictionModel(
        parts.mass_kg, 0 * parts.damping_N_s_per_m, parts.stiffness_N_per_m, parts.coupling_N_per_m
    )
    assert flutter_coefficient(undamped, 0.0, 1.0) == pytest.approx(0.3125, rel=1e-10)
    model = load("hoffmann_2dof.yaml")
    assert model.delayed_stiffness_N_per_m[0, 1] == pytest.approx(0.5 * 0.3 * 1.0e7)
    assert analyse_coupled(model, 0.001).delay_free_unstable == 0  # mu = 0.3 lies below mu*


def test_the_disc_file_has_two_doublets_and_one_contact():
    model = load("disc_4dof.yaml")
    roots = np.sort(np.sqrt(np.diag(model.stiffness_N_per_m)) / (2 * np.pi))
    assert roots == pytest.approx([1800.0, 1800.0, 4300.0, 4300.0], rel=1e-12)
    assert np.linalg.matrix_rank(model.delayed_stiffness_N_per_m) == 1
    result = analyse_coupled(model, 0.0008)
    assert result.delay_margin_s is not None and result.delay_margin_s > 0
    edges = [0.0] + [c.delay_s for c in result.crossings] + [result.tau_max_s]
    for a, b in list(zip(edges[:-1], edges[1:]))[:4]:
        assert result.unstable_count((a + b) / 2) == coupled_unstable_count(model, (a + b) / 2)
