"""The coupled propensity maps (squeal_delay.simulation.coupled_maps) of the bundled Hoffmann model, on a small grid:

- the exact counts against the spectral count (collocation, a second method) on cells of every kind;
- every sampled stable cell decays, and every unstable cell is run to an end (bounded, unbounded or its length);
- over N0 the bounded cycle scales with the preload (the contact law is positively homogeneous in x and N0);
- shards gathered give the one-process map bit for bit;
- a user's mistakes are refused, naming the setting.
"""

import dataclasses

import numpy as np
import pytest

from squeal_delay.errors import InputError
from squeal_delay.model.sheet import read_model_sheet
from squeal_delay.simulation.coupled_maps import (
    CoupledMapSpec,
    coupled_map_axes,
    coupled_map_plan,
    coupled_map_summary,
    simulate_coupled_plan,
)
from squeal_delay.stability.coupled_spectrum import coupled_unstable_count

SPEC = CoupledMapSpec(
    friction_points=5, delay_points=6, preload_points=4, min_duration_s=0.1, max_duration_s=0.6, check_cells=3
)


@pytest.fixture(scope="module")
def item():
    return next(m for m in read_model_sheet("config/coupled/models.tsv") if m.name == "hoffmann_2dof")


@pytest.fixture(scope="module")
def friction_map(item):
    plan, curves = coupled_map_plan(item, SPEC, "friction", shards=2)
    return plan, curves, simulate_coupled_plan(item, SPEC, "friction", plan)


def test_counts_are_the_spectral_counts(item, friction_map):
    plan, _, _ = friction_map
    for k in range(0, len(plan["cell"]), 4):
        mu, tau = float(plan["parameter_value"][k]), float(plan["delay_s"][k])
        assert plan["unstable_roots"][k] == coupled_unstable_count(item.file.friction.at(mu), tau), (mu, tau)
    assert {"unstable", "stable", "stable_check"} <= set(plan["role"])


def test_stable_cells_decay_and_runs_follow_their_roots(item, friction_map):
    plan, _, columns = friction_map
    summary = coupled_map_summary(item, SPEC, "friction", columns)
    assert summary["stable_checks"] and summary["stable_checks_all_decay"]
    for check in summary["stable_checks"]:
        assert check["growth_rate_1_s"] * SPEC.max_duration_s <= -5.0
    unstable = plan["role"] == "unstable"
    assert np.all(plan["growth_rate_1_s"][unstable] > 0)
    rest = plan["growth_rate_1_s"][~unstable]  # known only where a stable cell was looked at for the check
    assert np.all(np.isnan(rest) | (rest < 0))
    assert np.all(plan["max_duration_s"][plan["role"] == "stable"] == 0)
    assert np.all(columns["status"][plan["role"] == "stable"] == "not simulated")
    ran = columns["status"][unstable]
    assert set(ran) <= {"bounded", "unbounded", "not settled"} and "unbounded" in ran


def test_crossing_points_lie_where_the_count_changes(friction_map):
    plan, curves, _ = friction_map
    assert curves
    values = np.unique(plan["parameter_value"])
    for mu, tau, omega, tendency in curves:
        assert mu in values and tau > 0 and omega > 0 and tendency in (-1, 1)


def test_the_bounded_cycle_scales_with_the_preload(item):
    spec = dataclasses.replace(SPEC, delay_points=4, preload_points=3, max_duration_s=1.2)
    plan, _ = coupled_map_plan(item, spec, "preload")
    columns = simulate_coupled_plan(item, spec, "preload", plan)
    _, delays = coupled_map_axes(item, spec, "preload")
    assert np.array_equal(plan["unstable_roots"].reshape(3, -1), np.tile(plan["unstable_roots"][:4], (3, 1)))
    summary = coupled_map_summary(item, spec, "preload", columns)
    assert summary["status_of_unstable"].get("bounded", 0) >= 2
    assert summary["amplitude_per_preload_spread_rel"] <= 3 * spec.tol


def test_shards_gathered_are_the_whole_map(item, friction_map):
    plan, _, whole = friction_map
    parts = []
    for shard in (0, 1):
        mine = plan["shard"] == shard
        parts.append(simulate_coupled_plan(item, SPEC, "friction", {k: v[mine] for k, v in plan.items()}, threads=1))
    joined = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    order = np.argsort(joined["cell"])
    for key, value in whole.items():
        assert np.array_equal(np.asarray(joined[key])[order], np.asarray(value), equal_nan=value.dtype.kind == "f")


@pytest.mark.parametrize(
    "change, parameter",
    [({"friction_points": 1}, "friction_points"), ({"preload_factor_from": 0.0}, "preload_factor_from"),
     ({"min_duration_s": 0.05}, "min_duration_s"), ({"max_duration_s": 0.01}, "min_duration_s"),
     ({"pulse_start_s": 0.2}, "pulse_start_s"), ({"bound_factor": 1.0}, "bound_factor")],
)  # fmt: skip
def test_bad_settings_are_refused_by_name(change, parameter):
    with pytest.raises(InputError) as err:
        dataclasses.replace(SPEC, **change)
    assert err.value.parameter == parameter


def test_a_model_without_contacts_has_no_map():
    item = next(m for m in read_model_sheet("config/coupled/models.tsv") if m.name == "paper_mode")
    with pytest.raises(InputError, match="no contacts"):
        coupled_map_axes(item, SPEC, "friction")
    with pytest.raises(InputError, match="kind must be one of"):
        coupled_map_axes(item, SPEC, "pressure")
