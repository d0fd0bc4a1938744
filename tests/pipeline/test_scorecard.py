"""The scorecard decides each claim from the results, by code: statuses follow the values, not a table."""

import json
from pathlib import Path

import pytest

from squeal_delay.io import csv_text, json_text
from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.pipeline.paper import (
    PAIR_COMPARISON_COLUMNS,
    TABLE1_COMPARISON_COLUMNS,
    compare_rekasius_pairs,
    compare_table1,
    read_rekasius_pairs,
    read_table1,
)
from squeal_delay.pipeline.scorecard import NOT_APPLICABLE, STATUSES, evaluate_claims, read_claims
from squeal_delay.stability.direct import analyse
from squeal_delay.stability.tables import stability_summary

DATA = Path(__file__).resolve().parents[2] / "data" / "paper"


def sweep_json(expected, holds=True, against=False, shrinks=True):
    breaks = [{"between": [1.0, 2.0], "from": 0.0, "to": 0.0004, "follows_trend": not against, "reason": "r"}]
    return {
        "trend": {
            "expected": expected,
            "holds_within_segments": holds,
            "breaks": breaks,
            "violations": [] if holds else [{"between": [1, 2]}],
        },
        "onset_minus_natural_hz": {"first": 360.0, "last": 123.0, "size_shrinks": shrinks},
    }


@pytest.fixture
def results(tmp_path):
    analysis = analyse(PAPER_MODE, 0.0035)
    files = {
        "pairs": csv_text(
            PAIR_COMPARISON_COLUMNS, compare_rekasius_pairs(analysis, read_rekasius_pairs(DATA / "rekasius_pairs.csv"))
        ),
        "table1_vs_paper": csv_text(
            TABLE1_COMPARISON_COLUMNS, compare_table1(analysis, read_table1(DATA / "table1.csv"))
        ),
        "table1": json_text(stability_summary(analysis)),
        "simulation_summary": json_text(
            {
                "linear_runs": [
                    {"delay_s": 0.00029, "verdict": "stable (decays)", "envelope_ratio_last_two_windows": 0.2},
                    {"delay_s": 0.000292, "verdict": "unstable (grows)", "envelope_ratio_last_two_windows": 2.0},
                    {"delay_s": 0.00082, "verdict": "stable (decays)", "envelope_ratio_last_two_windows": 0.2},
                ],
                "contact_run": {
                    "bounded": True,
                    "contact_opens": True,
                    "delay_s": 0.0003,
                    "peak_ratio_positive_over_negative": 1.1,
                },
                "amplitude_vs_preload": {"slope_m_per_N": 2.4e-7, "max_relative_departure": 1e-6, "all_bounded": True},
            }
        ),
        "sim_vs_roots": "delay_s,root_freq_hz,psd_freq_hz,psd_freq_linear_history_hz\n0.000292,1734.2,1733.42,1734.0\n",
        "sweep_natural_frequency": json_text(sweep_json("decreasing", against=True)),
        "sweep_damping_ratio": json_text(sweep_json("increasing")),
        "sweep_coupling": json_text(sweep_json("decreasing", holds=False)),
        "onset": json_text({"linear_fit_freq_hz_vs_delay_s": {"r_squared": 0.996, "max_abs_deviation": 17.0}}),
        "disappearance": json_text({"threshold_delay_s": 0.00029136}),
        "tf_simulation": json_text(
            {"drop_rel": 0.02, "f_grow_hz": 1727.0, "f_bounded_hz": 1689.0, "f_fade_hz": 1727.5, "reasons": {}}
        ),
        "amplitude": "normal_force_N\n10\n",
    }
    paths = {}
    for key, text in files.items():
        path = tmp_path / (key + (".json" if text.lstrip().startswith("{") else ".csv"))
        path.write_text(text)
        paths[key] = path
    return paths


def by_id(rows):
    return {r["claim_id"]: r for r in rows}


def test_every_claim_gets_a_status_from_its_evaluator(results):
    claims = read_claims(DATA / "claims.csv")
    rows = evaluate_claims(claims, results)
    assert [r["claim_id"] for r in rows] == [c["claim_id"] for c in claims]
    assert all(r["status"] in STATUSES for r in rows)
    assert all(r["reason"] for r in rows if r["status"] == "differs")


def test_statuses_follow_the_values(results):
    rows = by_id(evaluate_claims(read_claims(DATA / "claims.csv"), results))
    assert rows["pair_omega1"]["status"] == "reproduced"
    assert rows["table1_row2"]["status"] == "reproduced within printed precision"  # 0.000816 printed 0.00081
    assert rows["table1_row8"]["status"] == "differs" and rows["table1_complete"]["status"] == "differs"
    assert rows["freq_psd"]["status"] == "reproduced"  # 1733.42 rounds to the printed 1733.4
    assert rows["trend_fig10"]["status"] == "differs"  # the fake sweep fails inside the crossing regime
    assert rows["trend_fig7"]["status"] == "reproduced" and "except" in rows["trend_fig7"]["reason"]
    assert rows["freq_return"]["status"] == "reproduced"  # 1727.5 vs 1727.0: within 0.2%


def test_a_changed_value_changes_the_status(results):
    Path(results["sim_vs_roots"]).write_text(
        "delay_s,root_freq_hz,psd_freq_hz,psd_freq_linear_history_hz\n0.000292,1734.2,1734.22,1734.0\n"
    )
    tf = json.loads(Path(results["tf_simulation"]).read_text()) | {"f_fade_hz": 1736.8}
    Path(results["tf_simulation"]).write_text(json_text(tf))
    rows = by_id(evaluate_claims(read_claims(DATA / "claims.csv"), results))
    assert rows["freq_psd"]["status"] == "differs" and "1734.220" in rows["freq_psd"]["computed_value"]
    assert rows["freq_return"]["status"] == "differs" and "changed delay" in rows["freq_return"]["reason"]


def test_unknown_evaluator_is_named(results, tmp_path):
    claims = [
        {"claim_id": "x", "location": "l", "claim": "c", "paper_value": "1", "evaluator": "nope", "link": "s"}
        | {"depends_on_mode": "yes"}
    ]
    with pytest.raises(ValueError, match="claim x: unknown evaluator 'nope'"):
        evaluate_claims(claims, results)


def test_with_another_mode_nothing_differs_because_of_the_mode(results):
    """Claims about the paper's mode are not applicable to another mode; the general trends are still decided."""
    other = ModeParameters(1800.0, 0.01, 5e7)
    rows = by_id(evaluate_claims(read_claims(DATA / "claims.csv"), results, other))
    general = {"trend_fig7", "trend_fig8", "trend_fig9", "trend_fig10"}
    for claim_id, row in rows.items():
        if claim_id in general:
            assert row["status"] != NOT_APPLICABLE
        else:
            assert row["status"] == NOT_APPLICABLE and "1800 Hz" in row["reason"], claim_id
    assert rows["trend_fig10"]["status"] == "differs"  # decided from the (fake) sweep, not by the mode


def test_the_papers_mode_is_scored(results):
    rows = evaluate_claims(read_claims(DATA / "claims.csv"), results, PAPER_MODE)
    assert not any(r["status"] == NOT_APPLICABLE for r in rows)


def test_the_tolerance_of_a_printed_number_is_half_a_unit_of_its_last_digit():
    from squeal_delay.pipeline.scorecard import printed_tolerance

    assert printed_tolerance("1733.4").startswith("±0.05:")
    assert printed_tolerance("-0.00535678").startswith("±5e-09:")
    assert printed_tolerance("10899.94704").startswith("±5e-06:")
    assert printed_tolerance("2").startswith("±0.5:")


def test_every_evaluator_of_the_claims_file_states_its_tolerance():
    from squeal_delay.pipeline.scorecard import TOLERANCES

    used = {c["evaluator"].split(":")[0] for c in read_claims(DATA / "claims.csv")}
    assert used <= set(TOLERANCES)


def test_scorecard_html_lists_what_differs_first_filters_by_status_and_escapes_every_cell():
    from squeal_delay.pipeline.scorecard import DIFFERS, REPRODUCED, SCORECARD_COLUMNS, scorecard_css, scorecard_html

    def row(i, status, claim="c"):
        return dict.fromkeys(SCORECARD_COLUMNS, "v") | {
            "claim_id": f"k{i}",
            "status": status,
            "claim": claim,
            "tolerance": f"tol{i}",
            "reason": f"why{i}",
        }

    rows = [row(1, REPRODUCED), row(2, DIFFERS, "<script>x</script>"), row(3, NOT_APPLICABLE), row(4, DIFFERS)]
    html = scorecard_html(rows)
    summary, table = html.split('<table class="scorecard">')
    assert "2 claims differ" in summary and summary.index('href="#claim-k2"') < summary.index('href="#claim-k4"')
    assert "claim-k1" not in summary and "<script>" not in html and "&lt;script&gt;" in html
    assert table.count("<tr class=") == 4 and all(f"<td>tol{i}</td>" in table for i in range(1, 5))
    assert 'id="show-differs"' in summary and "differs (2)" in summary and "all (4)" in summary
    assert scorecard_html(rows, hide_not_applicable=True).count("<tr class=") == 3
    css = scorecard_css()
    assert "body:has(#show-differs:checked) table.scorecard tbody tr:not(.status-differs)" in css
