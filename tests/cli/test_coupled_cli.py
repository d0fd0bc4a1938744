"""coupled-stability and coupled-roots through the real command line: model files as people write them."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.io
from cli_runs import in_process

from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.stability.direct import analyse

BIN = Path(sys.executable).parent / "squeal-delay"

HOFFMANN = {
    "dof_names": ["tangential", "normal"],
    "mass_kg": [[1.0, 0.0], [0.0, 1.0]],
    "damping_N_s_per_m": [[20.0, 0.0], [0.0, 20.0]],
    "stiffness_N_per_m": [[1.0e7, 2.0e6], [2.0e6, 1.3e7]],
    "friction": {"coupling_N_per_m": [[0.0, 1.0e7], [0.0, 0.0]], "coefficient": 0.3, "delayed_fraction": 1.0},
}


def run(*args, cwd, real=False):
    """The command through the console script (``real``) or its main in this process (tests/cli_runs.py)."""
    if not real:
        return in_process(args, cwd)
    return subprocess.run([str(BIN), *args], cwd=cwd, capture_output=True, text=True, timeout=60)


def test_the_paper_mode_as_a_model_file_gives_table_1(tmp_path):
    wn = PAPER_MODE.natural_frequency_rad_s
    model = {
        "mass_kg": [[1.0]],
        "damping_N_s_per_m": [[2 * PAPER_MODE.damping_rate_1_s]],
        "stiffness_N_per_m": [[wn * wn]],
        "delayed_stiffness_N_per_m": [[PAPER_MODE.coupling_per_s2]],
    }
    (tmp_path / "paper.json").write_text(json.dumps(model))
    proc = run("coupled-stability", "paper.json", "--tau-max-s", "0.005", "--format", "json", cwd=tmp_path, real=True)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    table = analyse(PAPER_MODE, 0.005)
    assert out["dof"] == 1 and out["delay_independent"] is False and out["unstable_at_zero_delay"] == 0
    assert [c["delay_s"] for c in out["crossings"]] == pytest.approx([c.delay_s for c in table.crossings], rel=1e-12)
    assert [c["unstable_after"] for c in out["crossings"]] == [c.unstable_after for c in table.crossings]
    assert out["delay_margin_s"] == pytest.approx(table.crossings[0].delay_s, rel=1e-12)


def test_matrix_market_and_npz_files_give_the_inline_table(tmp_path):
    """The same matrices inline, as Matrix Market files written by scipy.io.mmwrite (the stiffness as a symmetric
    sparse file), and as one .npz: the same crossings, digit for digit."""
    import yaml

    (tmp_path / "inline.yaml").write_text(yaml.safe_dump(HOFFMANN))
    from scipy.sparse import coo_matrix

    scipy.io.mmwrite(tmp_path / "M.mtx", np.array(HOFFMANN["mass_kg"]))
    scipy.io.mmwrite(tmp_path / "C.mtx", np.array(HOFFMANN["damping_N_s_per_m"]))
    scipy.io.mmwrite(tmp_path / "K.mtx", coo_matrix(np.array(HOFFMANN["stiffness_N_per_m"])), symmetry="symmetric")
    np.savez(tmp_path / "friction.npz", Kf=np.array(HOFFMANN["friction"]["coupling_N_per_m"]))
    files = {
        "mass_kg": "M.mtx",
        "damping_N_s_per_m": "C.mtx",
        "stiffness_N_per_m": "K.mtx",
        "friction": {"coupling_N_per_m": "friction.npz#Kf", "coefficient": 0.3},
    }
    (tmp_path / "model").mkdir()
    for name in ("M.mtx", "C.mtx", "K.mtx", "friction.npz"):
        (tmp_path / name).rename(tmp_path / "model" / name)
    (tmp_path / "model" / "files.yaml").write_text(yaml.safe_dump(files))
    a = run("coupled-stability", "inline.yaml", "--tau-max-s", "0.003", "--format", "csv", cwd=tmp_path)
    b = run("coupled-stability", "model/files.yaml", "--tau-max-s", "0.003", "--format", "csv", cwd=tmp_path)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    assert a.stdout == b.stdout and a.stdout.count("\n") >= 4


def test_coupled_roots_lists_the_rightmost_roots_with_their_residuals(tmp_path):
    import yaml

    (tmp_path / "h.yaml").write_text(yaml.safe_dump(HOFFMANN))
    proc = run("coupled-roots", "h.yaml", "--delay-s", "0.001", "--count", "4", "--format", "json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    roots = json.loads(proc.stdout)
    assert len(roots) == 4 and all(r["imag"] >= 0 and r["residual"] < 1e-12 for r in roots)
    assert [r["real"] for r in roots] == sorted((r["real"] for r in roots), reverse=True)
    table = json.loads(
        run("coupled-stability", "h.yaml", "--tau-max-s", "0.001", "--format", "json", cwd=tmp_path).stdout
    )
    unstable_pairs = sum(1 for r in roots if r["real"] > 0)
    assert 2 * unstable_pairs == table["crossings"][-1]["unstable_after"]


@pytest.mark.parametrize(
    "content, named",
    [
        ({**HOFFMANN, "mass_kg": [[1.0, 0.0]]}, "mass_kg: must be a square matrix"),
        ({**HOFFMANN, "mass_kg": [[0.0, 0.0], [0.0, 0.0]]}, "mass_kg: the mass matrix is singular"),
        ({**HOFFMANN, "damping_N_s_per_m": [[1.0, 0.0, 0.0]] * 3}, "damping_N_s_per_m: is 3 x 3, but the mass"),
        ({**HOFFMANN, "stiffness_N_per_m": [[1.0, "a"], [0.0, 1.0]]}, "stiffness_N_per_m: entry (1, 2) is 'a'"),
        ({k: v for k, v in HOFFMANN.items() if k != "damping_N_s_per_m"}, "damping_N_s_per_m: is missing"),
        ({**HOFFMANN, "stiffness_N_per_m": "missing.mtx"}, "stiffness_N_per_m: "),
        ({**HOFFMANN, "friction": {"coefficient": 0.3}}, "friction.coupling_N_per_m: is missing"),
        ({**HOFFMANN, "weight": 3}, "unknown key(s) 'weight'"),
        ({**HOFFMANN, "delayed_stiffness_N_per_m": [[1.0, 0.0], [0.0, 1.0]]}, "give either delayed_stiffness"),
    ],
)
def test_a_bad_model_exits_2_naming_the_file_and_the_key(tmp_path, content, named):
    import yaml

    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(content))
    proc = run("coupled-stability", "bad.yaml", "--tau-max-s", "0.001", cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "bad.yaml" in proc.stderr and named in proc.stderr and "Traceback" not in proc.stderr


def test_a_model_file_that_is_not_a_model_exits_2(tmp_path):
    (tmp_path / "nan.yaml").write_text(
        "mass_kg: [[.nan]]\ndamping_N_s_per_m: 0\nstiffness_N_per_m: 1\ndelayed_stiffness_N_per_m: 1\n"
    )
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    (tmp_path / "twice.yaml").write_text("mass_kg: 1\ndamping_N_s_per_m: 0\nstiffness_N_per_m: 1\nmass_kg: 2\n")
    for name, named in (
        ("nan.yaml", "mass_kg: entry (1, 1) is nan"),
        ("list.yaml", "a model file holds a mapping of keys"),
        ("twice.yaml", "key 'mass_kg' is given twice, on lines 1 and 4"),
    ):
        proc = run("coupled-stability", name, "--tau-max-s", "0.001", cwd=tmp_path)
        assert proc.returncode == 2 and named in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
        assert "config" not in proc.stderr  # a model file is not a config file
    proc = run("coupled-stability", "nowhere.yaml", "--tau-max-s", "0.001", cwd=tmp_path)
    assert proc.returncode == 2 and "nowhere.yaml: no such file" in proc.stderr


def test_abaqus_matrix_files_give_the_inline_table_and_name_the_dofs(tmp_path):
    """Stiffness and mass as Abaqus ``*MATRIX OUTPUT, FORMAT=MATRIX INPUT`` writes them (``row node, row dof, column
    node, column dof, value``, the lower triangle, node 7 with dofs 1 and 2), the damping in ``FORMAT=COORDINATE``
    (``row, column, value``), the friction coupling as a one-sided, unsymmetric matrix that must not be mirrored:
    the same crossings as inline, and the dofs named n7.u1, n7.u2."""
    import yaml

    (tmp_path / "inline.yaml").write_text(yaml.safe_dump(HOFFMANN))
    folder = tmp_path / "abaqus"
    folder.mkdir()
    (folder / "job_STIF2.mtx").write_text(
        "** stiffness, lower triangle\n7,1, 7,1,  1.00000000000000e+07\n7,2, 7,1,  2.00000000000000e+06\n"
        "7,2, 7,2,  1.30000000000000e+07\n"
    )
    (folder / "job_MASS2.mtx").write_text("7,1, 7,1,  1.0\n7,2, 7,2,  1.0\n")
    (folder / "job_DMPV2.mtx").write_text("1,1, 20.0\n2,2, 20.0\n")
    (folder / "friction.mtx").write_text("7,1, 7,2,  1.0e+07\n")  # upper only: tangential driven by normal
    files = {
        "mass_kg": "job_MASS2.mtx",
        "damping_N_s_per_m": "job_DMPV2.mtx",
        "stiffness_N_per_m": "job_STIF2.mtx",
        "friction": {"coupling_N_per_m": "friction.mtx", "coefficient": 0.3},
    }
    (folder / "model.yaml").write_text(yaml.safe_dump(files))
    a = run("coupled-stability", "inline.yaml", "--tau-max-s", "0.003", "--format", "csv", cwd=tmp_path)
    b = run("coupled-stability", "abaqus/model.yaml", "--tau-max-s", "0.003", "--format", "csv", cwd=tmp_path)
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    assert a.stdout == b.stdout
    table = run("coupled-stability", "abaqus/model.yaml", "--tau-max-s", "0.003", cwd=tmp_path).stdout
    assert "2 degrees of freedom (n7.u1, n7.u2)" in table


def test_a_damaged_abaqus_file_is_named_by_its_line(tmp_path):
    import yaml

    (tmp_path / "K.mtx").write_text("7,1, 7,1, 1.0e7\n7,2, 7,1\n")
    model = {**HOFFMANN, "stiffness_N_per_m": "K.mtx"}
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(model))
    proc = run("coupled-stability", "m.yaml", "--tau-max-s", "0.001", cwd=tmp_path)
    assert proc.returncode == 2 and "K.mtx, line 2: 4 fields" in proc.stderr and "Traceback" not in proc.stderr


def test_an_abaqus_friction_matrix_on_a_few_dofs_is_placed_among_the_models(tmp_path):
    """A contact's friction matrix written for its own nodes only (7.1 and 7.2 of a model of nodes 7 and 9) goes
    into the rows and columns of those labels; a label the model does not have is an error naming it."""
    import yaml

    stiffness = "7,1, 7,1, 1.0e7\n7,2, 7,2, 1.3e7\n9,1, 9,1, 2.0e7\n7,2, 7,1, 2.0e6\n"
    (tmp_path / "K.mtx").write_text(stiffness)
    (tmp_path / "M.mtx").write_text("7,1, 7,1, 1.0\n7,2, 7,2, 1.0\n9,1, 9,1, 1.0\n")
    (tmp_path / "Kf.mtx").write_text("7,1, 7,2, 1.0e7\n")
    model = {
        "mass_kg": "M.mtx",
        "damping_N_s_per_m": [[20.0, 0, 0], [0, 20.0, 0], [0, 0, 20.0]],
        "stiffness_N_per_m": "K.mtx",
        "friction": {"coupling_N_per_m": "Kf.mtx", "coefficient": 0.3},
    }
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(model))
    from squeal_delay.cli.coupled import read_model

    built = read_model(str(tmp_path / "m.yaml"))
    assert built.dof_names == ("n7.u1", "n7.u2", "n9.u1")
    np.testing.assert_array_equal(built.delayed_stiffness_N_per_m, [[0, 0.3e7, 0], [0, 0, 0], [0, 0, 0]])
    (tmp_path / "Kf.mtx").write_text("7,1, 8,2, 1.0e7\n")
    proc = run("coupled-stability", "m.yaml", "--tau-max-s", "0.001", cwd=tmp_path)
    assert proc.returncode == 2 and "degree(s) of freedom n8.u2 that" in proc.stderr, proc.stderr


def test_coupled_chart_writes_the_chart_whose_cells_the_collocation_confirms(tmp_path):
    import pandas as pd
    import yaml

    from squeal_delay.cli.coupled import read_model
    from squeal_delay.stability.coupled_spectrum import coupled_unstable_count

    (tmp_path / "h.yaml").write_text(yaml.safe_dump(HOFFMANN))
    args = ["--friction-from", "0", "--friction-to", "0.6", "--tau-max-s", "0.002"]
    proc = run(
        "coupled-chart", "h.yaml", *args, "--friction-points", "7", "--delay-points", "5", "--out", "c", cwd=tmp_path
    )
    assert proc.returncode == 0, proc.stderr
    for name in ("counts.parquet", "curves.csv", "chart.json", "chart.png", "chart.svg"):
        assert (tmp_path / "c" / name).is_file()
    counts = pd.read_parquet(tmp_path / "c" / "counts.parquet")
    assert len(counts) == 35 and set(counts.columns) == {"friction_coefficient", "delay_s", "unstable_roots"}
    parts = read_model(str(tmp_path / "h.yaml"), friction_only=True)
    for row in counts.iloc[[3, 17, 33]].itertuples():
        model = parts.at(row.friction_coefficient)
        assert row.unstable_roots == coupled_unstable_count(model, row.delay_s)
    summary = json.loads((tmp_path / "c" / "chart.json").read_text())
    assert 0.2 < summary["flutter_coefficient"] < 0.4
    (tmp_path / "d.yaml").write_text(
        yaml.safe_dump(
            {**{k: v for k, v in HOFFMANN.items() if k != "friction"}, "delayed_stiffness_N_per_m": [[0, 1e6], [0, 0]]}
        )
    )
    proc = run("coupled-chart", "d.yaml", *args, "--out", "d", cwd=tmp_path)
    assert proc.returncode == 2 and "needs the model's friction" in proc.stderr and not (tmp_path / "d").exists()


def test_both_routes_give_one_table_through_the_command_line(tmp_path):
    import yaml

    (tmp_path / "h.yaml").write_text(yaml.safe_dump(HOFFMANN))
    tables = [
        run("coupled-stability", "h.yaml", "--tau-max-s", "0.003", "--route", route, "--format", "json", cwd=tmp_path)
        for route in ("exact", "sweep")
    ]
    assert all(t.returncode == 0 for t in tables), tables[0].stderr + tables[1].stderr
    exact, sweep = (json.loads(t.stdout) for t in tables)
    assert [c["unstable_after"] for c in exact["crossings"]] == [c["unstable_after"] for c in sweep["crossings"]]
    assert [c["delay_s"] for c in sweep["crossings"]] == pytest.approx(
        [c["delay_s"] for c in exact["crossings"]], rel=1e-10
    )


def test_numbers_yaml_leaves_as_text_are_taken_as_numbers(tmp_path):
    """YAML 1.1 reads 1e7 and 3e-1 (no decimal point) as text, as an engineer writes them; the model is the same as
    with 1.0e+7 and 0.3."""
    written = (
        "mass_kg: [[1, 0], [0, 1]]\ndamping_N_s_per_m: [[20, 0], [0, 20]]\n"
        "stiffness_N_per_m: [[1e7, 2e6], [2e6, 1.3e7]]\n"
        "friction: {coupling_N_per_m: [[0, 1e7], [0, 0]], coefficient: 3e-1, delayed_fraction: 1}\n"
    )
    (tmp_path / "text.yaml").write_text(written)
    (tmp_path / "numbers.json").write_text(json.dumps(HOFFMANN))
    tables = [
        run("coupled-stability", name, "--tau-max-s", "0.002", "--format", "csv", cwd=tmp_path)
        for name in ("text.yaml", "numbers.json")
    ]
    assert tables[0].returncode == 0, tables[0].stderr
    assert tables[0].stdout == tables[1].stdout and tables[0].stdout.count("\n") > 2
