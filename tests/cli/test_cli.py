"""The squeal-delay command line: outputs and the handling of a user's mistakes."""

import csv
import io
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from squeal_delay.cli.main import main

PAPER_ARGS = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling", "3e7"]


def run(args, capsys):
    assert main(args) == 0
    return capsys.readouterr().out


def test_stability_csv_columns_and_values(capsys):
    out = run(["stability", *PAPER_ARGS, "--tau-max", "0.0035", "--format", "csv"], capsys)
    rows = list(csv.DictReader(io.StringIO(out)))
    assert out.splitlines()[0] == "tau_s,omega_rad_s,freq_hz,rekasius_T,root_tendency,unstable_before,unstable_after"
    assert len(rows) == 10
    assert float(rows[0]["tau_s"]) == pytest.approx(0.000291363, rel=1e-6)
    assert rows[0]["root_tendency"] == "1" and rows[0]["unstable_after"] == "2"
    # full double precision: the text is Python's shortest round-trip form
    assert repr(float(rows[0]["omega_rad_s"])) == rows[0]["omega_rad_s"]


def test_stability_table_states_the_stable_intervals(capsys):
    out = run(["stability", *PAPER_ARGS, "--tau-max", "0.0035"], capsys)
    assert "0 <= tau < 0.000291363 s" in out and "0.000816004 s < tau < 0.000867805 s" in out


def test_stability_respects_tau_max(capsys):
    out = run(["stability", *PAPER_ARGS, "--tau-max", "0.0005", "--format", "json"], capsys)
    data = json.loads(out)
    assert [round(c["tau_s"], 9) for c in data["crossings"]] == [0.000291363]
    assert data["regime"] == "two_frequencies"


def test_roots_csv(capsys):
    out = run(["roots", *PAPER_ARGS, "--delay", "0.0003", "--count", "3", "--format", "csv"], capsys)
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == ["real", "imag", "freq_hz", "residual"] and len(rows) == 3
    assert float(rows[0]["real"]) > 0 > float(rows[2]["real"])
    assert float(rows[0]["freq_hz"]) == pytest.approx(abs(float(rows[0]["imag"])) / 6.283185307179586)


def test_negative_coupling_is_read_as_a_number(capsys):
    out = run(
        [
            "stability",
            "--natural-frequency-hz",
            "1500",
            "--damping-ratio",
            "0.005",
            "--coupling",
            "-3e7",
            "--tau-max",
            "0.001",
            "--format",
            "json",
        ],
        capsys,
    )
    assert json.loads(out)["mode"]["coupling_per_s2"] == -3e7


def stability(**override):
    """Arguments of `stability` for the paper's mode and tau_max = 1 ms, with some values replaced."""
    values = {"--natural-frequency-hz": "1500", "--damping-ratio": "0.005", "--coupling": "3e7", "--tau-max": "0.001"}
    values.update({f"--{k.replace('_', '-')}": v for k, v in override.items()})
    return ["stability", *[item for pair in values.items() for item in pair]]


@pytest.mark.parametrize(
    "args, option",
    [
        (stability(natural_frequency_hz="-1"), "--natural-frequency-hz"),
        (stability(natural_frequency_hz="0"), "--natural-frequency-hz"),
        (stability(damping_ratio="-0.1"), "--damping-ratio"),
        (stability(damping_ratio="nan"), "--damping-ratio"),
        (stability(coupling="abc"), "--coupling"),
        (stability(tau_max="0"), "--tau-max"),
        (stability(tau_max="-1e-3"), "--tau-max"),
        (stability(format="xml"), "--format"),
        (["roots", *PAPER_ARGS, "--delay", "-0.001"], "--delay"),
        (["roots", *PAPER_ARGS, "--delay", "inf"], "--delay"),
        (["roots", *PAPER_ARGS, "--delay", "0.001", "--count", "0"], "--count"),
        (["roots", *PAPER_ARGS, "--delay", "1.0"], "points"),  # beyond the collocation's size limit
    ],
)
def test_bad_input_exits_2_naming_the_option(args, option):
    proc = subprocess.run([sys.executable, "-m", "squeal_delay.cli.main", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert option in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_console_script_is_installed():
    script = Path(sys.executable).parent / "squeal-delay"
    proc = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.startswith("squeal-delay ")


def test_large_collocation_reports_progress():
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", "roots", *PAPER_ARGS, "--delay", "0.05", "--count", "2"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0 and "collocation eigenproblem" in proc.stderr


SIM = ["simulate", *PAPER_ARGS, "--duration", "0.05"]


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_simulate_writes_the_columns(tmp_path, suffix):
    from squeal_delay.io import read_columns
    from squeal_delay.model.mode import PAPER_MODE
    from squeal_delay.simulation.inputs import ContactSeparation, Excitation
    from squeal_delay.simulation.simulate import simulate

    out = tmp_path / f"run{suffix}"
    assert main([*SIM, "--delay", "0.0003", "--contact-separation", "--normal-force", "50", "--out", str(out)]) == 0
    data = read_columns(out)
    assert list(data) == ["t_s", "x_m", "v_m_s", "a_m_s2", "normal_force_N"]
    # the CLI's defaults are the pipeline's assumptions of config/config.yaml: a 100 m/s^2 pulse from 0.01 s for
    # 0.1 ms, mu = 0.3, m = 0.1 kg, dt = 1e-5 s, Hermite history
    expected = simulate(
        PAPER_MODE, 0.0003, 0.05, 1e-5, "hermite", Excitation(100.0, 0.01, 1e-4), ContactSeparation(50.0, 0.3, 0.1)
    )
    np.testing.assert_array_equal(data["x_m"], expected.x_m)  # the text round-trips every double
    assert len(data["t_s"]) == 5001


def test_simulate_sixth_order_scheme(tmp_path):
    from squeal_delay.io import read_columns
    from squeal_delay.model.mode import PAPER_MODE
    from squeal_delay.simulation.inputs import Excitation
    from squeal_delay.simulation.simulate import simulate

    out = tmp_path / "run.csv"
    assert main([*SIM, "--delay", "0.0003", "--scheme", "rk6", "--out", str(out)]) == 0
    expected = simulate(PAPER_MODE, 0.0003, 0.05, 1e-5, "quintic", Excitation(100.0, 0.01, 1e-4), scheme="rk6")
    np.testing.assert_array_equal(read_columns(out)["x_m"], expected.x_m)
    rk4 = simulate(PAPER_MODE, 0.0003, 0.05, 1e-5, "hermite", Excitation(100.0, 0.01, 1e-4))
    assert not np.array_equal(expected.x_m, rk4.x_m)  # the option reached the engine


def test_simulate_linear_history_and_schedule(tmp_path):
    from squeal_delay.io import read_columns

    out = tmp_path / "run.csv"
    args = [*SIM, "--delay-schedule", "0:0.0003,0.02:0.0003,0.04:0.00029", "--history", "linear", "--out", str(out)]
    assert main(args) == 0
    assert list(read_columns(out)) == ["t_s", "x_m", "v_m_s", "a_m_s2"]


def test_simulate_output_spacing_coarser_steps(tmp_path, capsys):
    """--output-dt-s writes the run every 1e-5 s from 4e-5 s RK6 steps; the rows on the steps are the steps."""
    from squeal_delay.io import read_columns
    from squeal_delay.model.mode import PAPER_MODE
    from squeal_delay.simulation.inputs import Excitation
    from squeal_delay.simulation.simulate import simulate

    out = tmp_path / "run.csv"
    args = [*SIM, "--delay", "0.0003", "--scheme", "rk6", "--dt", "4e-5", "--output-dt-s", "1e-5", "--out", str(out)]
    assert main(args) == 0
    data = read_columns(out)
    assert len(data["t_s"]) == 5001 and data["t_s"][1] == 1e-5
    steps = simulate(PAPER_MODE, 0.0003, 0.05, 4e-5, "quintic", Excitation(100.0, 0.01, 1e-4), scheme="rk6")
    np.testing.assert_array_equal(data["x_m"][::4], steps.x_m)


@pytest.mark.parametrize("value", ["0", "0.06", "1e-12", "nan"])
def test_simulate_bad_output_spacing(tmp_path, capsys, value):
    out = tmp_path / "run.csv"
    try:
        code = main([*SIM, "--delay", "0.0003", "--output-dt-s", value, "--out", str(out)])
    except SystemExit as stop:  # argparse's own refusals
        code = stop.code
    assert code == 2
    err = capsys.readouterr().err
    assert "--output-dt-s" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "extra, option",
    [
        (["--delay", "0.000001"], "--delay"),
        (["--delay", "0.0003", "--dt", "0"], "--dt"),
        (["--delay-schedule", "0:0.0003,x"], "--delay-schedule"),
        (["--delay-schedule", "0:0.0003,0.1:0.000001"], "--delay-schedule"),
        (["--delay", "0.0003", "--normal-force", "50"], "--normal-force"),
        (["--delay", "0.0003", "--contact-separation"], "--normal-force"),
        (["--delay", "0.0003", "--contact-separation", "--normal-force", "-5"], "--normal-force"),
        (["--delay", "0.0003", "--history", "cubic"], "--history"),
        (["--delay", "0.0003", "--scheme", "rk6", "--history", "hermite"], "--history"),
        (["--delay", "0.0003", "--history", "quintic"], "--history"),
        (["--delay", "0.0003", "--scheme", "rk8"], "--scheme"),
        (["--delay", "0.0003", "--scheme", "rk6", "--dt", "8e-5"], "--dt"),
        (["--delay", "0.0003", "--impulse-width", "0"], "--impulse-width"),
    ],
)
def test_simulate_bad_input(tmp_path, extra, option):
    out = tmp_path / "run.csv"
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", *SIM, *extra, "--out", str(out)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and option in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["run.txt", "missing/run.csv"])
def test_simulate_bad_output_path(tmp_path, name):
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", *SIM, "--delay", "0.0003", "--out", str(tmp_path / name)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and "--out" in proc.stderr


def test_tf_metrics_json_keys(capsys):
    path = Path(__file__).resolve().parents[2] / "data/test_signal/test_signal.csv"
    out = run(["tf-metrics", str(path), "--column", "accel_m_s2", "--format", "json"], capsys)
    data = json.loads(out)
    assert {"f_grow_hz", "f_bounded_hz", "drop_rel", "t_bounded_s", "f_fade_hz", "asymmetry"} <= set(data)
    assert data["f_bounded_hz"] == pytest.approx(1690.0, rel=2e-3)


@pytest.mark.parametrize("content, problem", [("", "empty"), ("t_s,x\n0,1\n0.1,nan\n", "NaN")])
def test_tf_metrics_bad_file_exits_2(tmp_path, content, problem):
    path = tmp_path / "s.csv"
    path.write_text(content)
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", "tf-metrics", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and str(path) in proc.stderr and problem in proc.stderr
    assert "Traceback" not in proc.stderr


def test_propensity_table_ranks_the_bundled_sheet(capsys):
    out = run(["propensity", "config/modes.tsv"], capsys)
    lines = out.splitlines()
    assert "8 modes" in lines[0]
    ranks = {line.split()[1]: int(line.split()[0]) for line in lines[2:]}
    assert ranks["strong_coupling"] == 1  # unstable at tau = 0
    assert ranks["weak_coupling"] == 8  # no delay destabilizes it
    assert ranks["caliper_6800hz"] < ranks["disc_3100hz"] < ranks["pad_2400hz"] < ranks["paper"]


def test_propensity_json(capsys):
    out = json.loads(run(["propensity", "config/modes.tsv", "--format", "json"], capsys))
    paper = next(m for m in out["modes"] if m["mode"] == "paper")
    assert paper["regime"] == "two_crossings" and paper["unstable_at_zero_delay"] is False
    assert f"{paper['min_delay_s']:.6f}" == "0.000291"


@pytest.mark.parametrize(
    "content, fragment",
    [
        (
            "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\na\t1500\t-1\t3e7\n",
            "row 1 (line 2), column 'damping_ratio'",
        ),
        ("mode,natural_frequency_hz,damping_ratio,coupling_per_s2\na,1500,0.1,3e7\n", "tab-separated"),
        (None, "file not found"),
    ],
)
def test_propensity_bad_sheet_exits_2_and_writes_nothing(tmp_path, content, fragment):
    path = tmp_path / "brake.tsv"
    if content is not None:
        path.write_text(content)
    before = sorted(tmp_path.iterdir())
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", "propensity", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert fragment in proc.stderr and "Traceback" not in proc.stderr
    assert sorted(tmp_path.iterdir()) == before


# --- orbit, orbit-branch -----------------------------------------------------------------------------------------

CONTACT_ARGS = ["--contact-separation", "--normal-force", "50"]


def test_orbit_json_has_the_keys_and_the_issues_values(capsys, tmp_path):
    wave = tmp_path / "cycle.csv"
    out = run(
        ["orbit", *PAPER_ARGS, "--delay", "0.0003", *CONTACT_ARGS, "--format", "json", "--waveform", str(wave)], capsys
    )
    data = json.loads(out)
    for key in (
        "status",
        "period_s",
        "freq_hz",
        "x_max_m",
        "x_min_m",
        "open_fraction",
        "floquet_max_abs",
        "trivial_multiplier_error",
        "stable",
    ):
        assert key in data
    assert data["status"] == "orbit" and data["stable"] is True
    assert data["x_max_m"] == pytest.approx(1.2221e-5, rel=5e-5) and data["freq_hz"] == pytest.approx(
        1689.06, abs=0.005
    )
    assert data["period_s"] == pytest.approx(1 / data["freq_hz"], rel=1e-14)
    rows = list(csv.DictReader(wave.open()))
    x = np.array([float(r["x_m"]) for r in rows])
    t = np.array([float(r["t_s"]) for r in rows])
    assert x.max() == pytest.approx(data["x_max_m"], rel=1e-3) and t[-1] < data["period_s"]


@pytest.mark.parametrize("delay, status", [("0.00029", "no_orbit_equilibrium_stable"), ("0.0005", "unbounded")])
def test_orbit_status_outside_the_band(capsys, delay, status):
    data = json.loads(run(["orbit", *PAPER_ARGS, "--delay", delay, *CONTACT_ARGS, "--format", "json"], capsys))
    assert data["status"] == status and data["x_max_m"] is None and data["stable"] is None


def test_orbit_table_reads_like_a_sentence(capsys):
    out = run(["orbit", *PAPER_ARGS, "--delay", "0.0003", *CONTACT_ARGS], capsys)
    assert "status: orbit, stable" in out and "frequency: 1689.0598" in out and "describing function" in out


def test_orbit_branch_csv_rows_and_bifurcation_lines(capsys):
    import pandas as pd

    out = run(["orbit-branch", *PAPER_ARGS, "--delay-from", "0.00028", "--delay-to", "0.00032", *CONTACT_ARGS], capsys)
    assert out.splitlines()[0] == (
        "delay_s,period_s,freq_hz,x_max_m,x_min_m,open_fraction,floquet_max_abs,stable,df_x_max_m,coupling_per_s2,branch"
    )
    table = pd.read_csv(io.StringIO(out), comment="#")
    assert table["delay_s"].between(0.00028, 0.00032).all() and table["stable"].all()
    assert table["x_max_m"].is_monotonic_increasing  # the amplitude grows towards the edge
    notes = [line for line in out.splitlines() if line.startswith("#")]
    assert any("edge at delay_s=0.000310436" in n for n in notes)
    assert any("describing function puts its edge at" in n for n in notes)


def test_orbit_branch_in_coupling_with_evenly_spaced_points(capsys):
    import pandas as pd

    out = run(
        [
            "orbit-branch",
            *PAPER_ARGS,
            "--delay",
            "0.0003",
            "--coupling-from",
            "2e7",
            "--coupling-to",
            "4e7",
            "--points",
            "20",
            *CONTACT_ARGS,
        ],
        capsys,
    )
    table = pd.read_csv(io.StringIO(out), comment="#")
    assert len(table) == 20 and (table["delay_s"] == 0.0003).all()
    steps = np.diff(table["coupling_per_s2"])
    assert np.allclose(steps, steps[0], rtol=1e-9)


# --- unit-named options, their old spellings, typos and unit slips ---------------------------------------------

NEW_PAPER_ARGS = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling-per-s2", "3e7"]


def test_the_unit_named_options_and_their_old_spellings_give_the_same_outputs(capsys, tmp_path):
    new = run(["stability", *NEW_PAPER_ARGS, "--tau-max-s", "0.0035", "--format", "csv"], capsys)
    old = run(["stability", *PAPER_ARGS, "--tau-max", "0.0035", "--format", "csv"], capsys)
    assert new == old and float(next(csv.DictReader(io.StringIO(new)))["tau_s"]) == pytest.approx(0.000291, abs=5e-7)
    sim = ["--contact-separation", "--impulse-amplitude-m-s2", "200", "--impulse-start-s", "0.001", "--dt-s", "1e-5"]
    run(
        [
            "simulate",
            *NEW_PAPER_ARGS,
            "--delay-s",
            "3e-4",
            "--duration-s",
            "0.02",
            "--normal-force-N",
            "50",
            "--modal-mass-kg",
            "0.1",
            "--impulse-width-s",
            "1e-4",
            *sim,
            "--out",
            str(tmp_path / "new.csv"),
        ],
        capsys,
    )
    sim_old = [a.replace("-m-s2", "").replace("-start-s", "-start").replace("--dt-s", "--dt") for a in sim]
    run(
        [
            "simulate",
            *PAPER_ARGS,
            "--delay=3e-4",
            "--duration",
            "0.02",
            "--normal-force",
            "50",
            "--modal-mass",
            "0.1",
            "--impulse-width",
            "1e-4",
            *sim_old,
            "--out",
            str(tmp_path / "old.csv"),
        ],
        capsys,
    )
    assert (tmp_path / "new.csv").read_bytes() == (tmp_path / "old.csv").read_bytes()


def test_the_help_shows_only_the_unit_named_spellings(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = capsys.readouterr().out
    for flag in ("--delay-s", "--duration-s", "--dt-s", "--normal-force-N", "--coupling-per-s2", "--modal-mass-kg"):
        assert flag in text
    for old in ("--delay ", "--duration ", "--dt ", "--normal-force ", "--coupling ", "--modal-mass "):
        assert old not in text


@pytest.mark.parametrize(
    "args, expected",
    [
        (["stability", "--natural-frequency", "1500"], "'--natural-frequency'; did you mean --natural-frequency-hz?"),
        (["stability", *NEW_PAPER_ARGS, "--tau_max", "1e-3"], "'--tau_max'; did you mean --tau-max-s?"),
        (["stability", *NEW_PAPER_ARGS, "--tau-max-s", "1e-3", "--formt", "csv"], "did you mean --format?"),
        (["simulat"], "did you mean simulate?"),
    ],
)
def test_abbreviations_are_refused_and_a_typo_gets_the_nearest_option(args, expected, capsys):
    with pytest.raises(SystemExit) as stop:
        main(args)
    assert stop.value.code == 2
    assert expected in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, expected",
    [
        (
            ["stability", *PAPER_ARGS[:2], "--damping-ratio", "5", "--coupling-per-s2", "3e7", "--tau-max-s", "1e-3"],
            "--damping-ratio 5 is above 1",
        ),
        (["stability", *NEW_PAPER_ARGS, "--tau-max-s", "1e-3", "--format", "csv"], None),
    ],
)
def test_a_probable_unit_slip_is_warned_about_and_the_command_still_runs(args, expected, capsys):
    assert main(args) == 0
    captured = capsys.readouterr()
    assert (expected in captured.err if expected else captured.err == "") and captured.out


def test_a_delay_in_milliseconds_by_mistake_is_warned_about(capsys, tmp_path):
    out = tmp_path / "x.parquet"
    assert (
        main(
            [
                "simulate",
                *NEW_PAPER_ARGS,
                "--delay-s",
                "0.02",
                "--dt-s",
                "1e-4",
                "--duration-s",
                "0.05",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "--delay-s 0.02 is 20 ms, above 0.01 s" in capsys.readouterr().err and out.exists()


def test_a_delay_of_fewer_than_ten_steps_is_warned_about(capsys, tmp_path):
    out = tmp_path / "x.parquet"
    assert (
        main(
            [
                "simulate",
                *NEW_PAPER_ARGS,
                "--delay-s",
                "5e-5",
                "--dt-s",
                "1e-5",
                "--duration-s",
                "0.02",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "--delay-s 5e-05 is under ten steps of --dt-s 1e-05" in capsys.readouterr().err and out.exists()


def test_a_negative_coupling_reads_as_a_number_in_both_spellings(capsys):
    for flag in ("--coupling-per-s2", "--coupling"):
        out = run(
            [
                "roots",
                "--natural-frequency-hz",
                "1500",
                "--damping-ratio",
                "0.005",
                flag,
                "-3e7",
                "--delay-s",
                "3e-4",
                "--format",
                "json",
            ],
            capsys,
        )
        assert json.loads(out)


# --- how a simulated file was made -------------------------------------------------------------------------------


def test_a_simulated_file_records_its_parameters_and_what_the_run_did(capsys, tmp_path):
    """Parquet: in the file's key-value metadata (read here by pyarrow itself); CSV: in run.csv.json. A linear
    unstable run of 5 s grows past 1 m: the command warns and the metadata says so."""
    import pyarrow.parquet as pq

    args = [*NEW_PAPER_ARGS, "--delay-s", "3e-4", "--duration-s", "2", "--dt-s", "1e-5"]
    assert main(["simulate", *args, "--out", str(tmp_path / "run.parquet")]) == 0
    err = capsys.readouterr().err
    assert "past 1 m" in err
    meta = json.loads(pq.ParquetFile(tmp_path / "run.parquet").schema_arrow.metadata[b"squeal_delay"])
    p = meta["parameters"]
    assert (p["natural_frequency_hz"], p["coupling_per_s2"], p["delay_s"], p["duration_s"], p["dt_s"]) == (
        1500.0,
        3e7,
        3e-4,
        2.0,
        1e-5,
    )
    assert p["scheme"] == "rk4" and p["history"] == "hermite" and meta["rows"] == 200001
    assert meta["grew_past_1_m"] is True and meta["max_abs_x_m"] > 1 and meta["accurate"] is True
    assert main(["simulate", *args, "--out", str(tmp_path / "run.csv")]) == 0
    companion = json.loads((tmp_path / "run.csv.json").read_text())
    assert companion == meta


def test_the_accuracy_bound_is_where_rk4s_amplitude_drifts_by_1e_3_a_period(capsys, tmp_path):
    """RK4's amplification at z = i y, from its polynomial (independent of the engine): under 1e-3 a period at the
    bound the command takes as accurate, over it just past; a step past the bound is warned about."""
    import math

    import pyarrow.parquet as pq

    from squeal_delay.cli.simulation import RK4_ACCURATE

    def drift(y):
        return (1 - abs(complex(1 - y * y / 2 + y**4 / 24, y - y**3 / 6))) * 2 * math.pi / y

    assert drift(RK4_ACCURATE) < 1e-3 < drift(RK4_ACCURATE * 1.1)
    # the paper's mode: |s|_max = sqrt(omega_n^2 + k_n) + 2 n = 11 003 1/s, so the bound is dt = 4.09e-5 s
    for dt, accurate in (("4e-5", True), ("6e-5", False)):
        out = tmp_path / f"run{dt}.parquet"
        assert (
            main(
                [
                    "simulate",
                    *NEW_PAPER_ARGS,
                    "--contact-separation",
                    "--normal-force-N",
                    "50",
                    "--delay-s",
                    "3e-4",
                    "--duration-s",
                    "0.05",
                    "--dt-s",
                    dt,
                    "--out",
                    str(out),
                ]
            )
            == 0
        )
        warned = "leaves the range where RK4 is accurate" in capsys.readouterr().err
        meta = json.loads(pq.ParquetFile(out).schema_arrow.metadata[b"squeal_delay"])
        assert meta["accurate"] is accurate and warned is not accurate
        assert meta["accurate_dt_s_max"] == pytest.approx(RK4_ACCURATE / 11003.3, rel=1e-3)


# --- sweep, chart, map: the pipeline's files without Snakemake ---------------------------------------------------

ROOT = Path(__file__).resolve().parents[2]


def _golden_compare(built: Path, golden: Path):
    sys.path.insert(0, str(ROOT / "tests"))
    from golden_check import _compare_values, _load

    moved: list = []
    _compare_values(_load(built), _load(golden), built.name, moved, {})
    return moved


def test_sweep_and_chart_write_the_pipelines_files(tmp_path, capsys, monkeypatch):
    """The same files as the rules, in the same layout: compared with the build's golden outputs (tests/golden,
    written by Snakemake), numbers within 1e-6."""
    monkeypatch.chdir(ROOT)
    assert main(["sweep", "--results-dir", str(tmp_path)]) == 0
    assert main(["chart", "tau_coupling", "--results-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "(config: config/config.yaml)" in out and out.count("wrote ") == 6 + 3
    for rel in (
        "sweeps/min_delay_vs_natural_frequency.csv",
        "sweeps/min_delay_vs_natural_frequency.json",
        "sweeps/min_delay_vs_damping_ratio.csv",
        "sweeps/min_delay_vs_coupling.json",
        "charts/chart_tau_coupling.json",
    ):
        assert _golden_compare(tmp_path / rel, ROOT / "tests/golden" / rel) == [], rel
    assert (tmp_path / "charts/chart_tau_coupling.npy").stat().st_size > 0
    assert not (tmp_path / "charts/chart_tau_frequency.json").exists()


def test_figures_draws_the_pipelines_figures_of_what_was_written(tmp_path, capsys, monkeypatch):
    from squeal_delay.pipeline.integrity import damage

    monkeypatch.chdir(ROOT)
    assert main(["sweep", "natural_frequency", "--figures", "--results-dir", str(tmp_path)]) == 0
    drawn = sorted(p.name for p in (tmp_path / "figures").iterdir())
    assert drawn == ["fig07.png", "fig07.svg", "fig08.png", "fig08.svg"]
    assert all(damage(tmp_path / "figures" / n) is None for n in drawn)
    assert "natural frequency f_n (Hz)" in (tmp_path / "figures/fig07.svg").read_text()
    assert capsys.readouterr().out.count("wrote ") == 2 + 4


def test_a_users_config_file_changes_what_sweep_writes(tmp_path, capsys):
    config = tmp_path / "mine.yaml"
    config.write_text("mode:\n  natural_frequency_hz: 900.0\nsweeps:\n  coupling:\n    points: 5\n")
    assert main(["sweep", "coupling", "--configfile", str(config), "--results-dir", str(tmp_path / "r")]) == 0
    with open(tmp_path / "r/sweeps/min_delay_vs_coupling.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 5
    summary = json.loads((tmp_path / "r/sweeps/min_delay_vs_coupling.json").read_text())
    assert summary["base_mode"]["natural_frequency_hz"] == 900.0
    assert "mine.yaml" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["sweep", "stiffness"], "argument PARAMETER: 'stiffness' is not one of the config's sweeps"),
        (["chart", "tau_damping"], "argument PLANE: 'tau_damping' is not one of the config's charts"),
        (["sweep", "--configfile", "no/such.yaml"], "argument --configfile: no/such.yaml: no such file"),
        (["map", "--results-dir", "README.md"], "argument --results-dir: 'README.md' is a file, not a folder"),
        (["map", "--results-dir", "/proc/x"], "argument --results-dir: cannot write under '/proc/x'"),
        (["sweep", "--results-dir", ""], "argument --results-dir: must name a folder, got an empty string"),
    ],
)
def test_pipeline_steps_bad_input_exits_2_naming_the_argument(args, fragment, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    with pytest.raises(SystemExit) as stop:
        main(args)
    assert stop.value.code == 2
    assert fragment in capsys.readouterr().err


def test_a_bad_config_key_is_named_and_nothing_is_written(tmp_path, capsys):
    config = tmp_path / "bad.yaml"
    config.write_text("sweeps:\n  coupling:\n    points: -3\n")
    with pytest.raises(SystemExit) as stop:
        main(["sweep", "--configfile", str(config), "--results-dir", str(tmp_path / "r")])
    assert stop.value.code == 2
    assert "sweeps.coupling.points" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def _on_a_terminal(args, cwd):
    """Run the console script with stdout and stderr on a pseudo-terminal (100 columns); its output."""
    import fcntl
    import os
    import pty
    import select
    import struct
    import termios

    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    exe = Path(sys.executable).with_name("squeal-delay")
    proc = subprocess.Popen([str(exe), *args], stdout=slave, stderr=slave, stdin=subprocess.DEVNULL, cwd=cwd)
    os.close(slave)
    out = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.5)
        if ready:
            try:
                data = os.read(master, 65536)
            except OSError:
                break
            if not data:
                break
            out += data
        elif proc.poll() is not None:
            break
    proc.wait()
    os.close(master)
    return proc.returncode, out.decode(errors="replace")


def test_the_map_shows_a_progress_bar_on_a_terminal_and_none_in_a_pipe(tmp_path):
    """The map takes seconds: on a terminal a tqdm bar counts its simulated seconds; piped, stderr stays empty;
    both write the same bytes. (A map of half the config's coupling values, seconds of work still; the full map
    through the command line is the reproducibility check's, byte for byte against the rules' and so the golden
    files.)"""
    small = tmp_path / "small.yaml"
    small.write_text("maps:\n  points: 100\n")
    args = ["map", "--configfile", str(small), "--results-dir"]
    code, shown = _on_a_terminal([*args, str(tmp_path / "a")], ROOT)
    assert code == 0, shown
    assert "map:" in shown and "s simulated/s" in shown and re.search(r"/\d+ \[", shown), shown
    proc = subprocess.run(
        [str(Path(sys.executable).with_name("squeal-delay")), *args, str(tmp_path / "b")],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert proc.returncode == 0 and proc.stderr == "" and "simulated/s" not in proc.stdout
    a, b = (tmp_path / d / "maps/propensity_map.parquet" for d in ("a", "b"))
    assert a.read_bytes() == b.read_bytes()
    summary = json.loads((tmp_path / "a/maps/propensity_map.json").read_text())
    assert summary["cells"] == 100 * 200, summary.get("cells")


def test_check_config_accepts_what_the_pipeline_accepts_and_names_the_key_it_refuses(tmp_path, capsys, monkeypatch):
    """The same file through check-config and through the pipeline's merge: a valid override is valid, a value
    past the schema's maximum is refused naming its key, and a later file overrides an earlier one."""
    monkeypatch.chdir(tmp_path)  # no config/config.yaml here: the schema's defaults, then the files
    shutil.copytree(ROOT / "config" / "coupled", tmp_path / "config" / "coupled")  # the sheets the defaults name
    shutil.copy(ROOT / "config" / "modes.tsv", tmp_path / "config" / "modes.tsv")
    (tmp_path / "ok.yaml").write_text("mode:\n  natural_frequency_hz: 1800.0\n")
    (tmp_path / "big.yaml").write_text("mode:\n  natural_frequency_hz: 2.0e+9\n")
    assert main(["check-config", "ok.yaml"]) == 0
    assert (
        capsys.readouterr().out
        == "valid: ok.yaml (merged over the schema's defaults), with its mode and models sheets\n"
    )
    with pytest.raises(SystemExit) as stop:
        main(["check-config", "ok.yaml", "big.yaml"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "argument FILE: config key 'mode.natural_frequency_hz' = 2000000000.0" in err and "maximum" in err
    assert main(["check-config", "big.yaml", "ok.yaml"]) == 0  # the later file wins, as with snakemake
    capsys.readouterr()
    (tmp_path / "config" / "coupled" / "disc_4dof.yaml").write_text("mass_kg: [[1, 0], [0, 0]]\n")
    with pytest.raises(SystemExit) as stop:  # a model file the models sheet names, checked as the workflow does
        main(["check-config", "ok.yaml"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "config key 'coupled.sheet'" in err and "disc_4dof.yaml" in err, err


def test_check_config_checks_the_recording_sheet_as_the_workflow_does(tmp_path, capsys, monkeypatch):
    """A sound-pressure recording's trigger and condition channels are looked up in its file (npTDMS wrote it)."""
    from nptdms import ChannelObject, TdmsWriter

    monkeypatch.chdir(tmp_path)
    shutil.copytree(ROOT / "config" / "coupled", tmp_path / "config" / "coupled")
    shutil.copy(ROOT / "config" / "modes.tsv", tmp_path / "config" / "modes.tsv")
    props = {"wf_increment": 1.0 / 25600, "unit_string": "Pa"}
    with TdmsWriter("dyno.tdms") as writer:
        writer.write_segment(
            [ChannelObject("rig", "mic", np.random.default_rng(1).normal(0, 0.1, 25600), properties=props)]
            + [ChannelObject("rig", "pressure_bar", np.zeros(25600), properties=props | {"unit_string": "bar"})]
        )
    head = "recording\tpath\tchannel\tquantity\ttrigger_channel\ttrigger_above\tspeed_channel\n"
    (tmp_path / "c.yaml").write_text("campaign:\n  sheet: rec.tsv\n")
    (tmp_path / "rec.tsv").write_text(head + "a\tdyno.tdms\tmic\tsound_pressure\tpressure_bar\t1\tspeed\n")
    with pytest.raises(SystemExit) as stop:
        main(["check-config", "c.yaml"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "config key 'campaign.sheet': rec.tsv: recording 'a', column 'speed_channel'" in err
    assert "no channel 'speed'" in err, err
    (tmp_path / "rec.tsv").write_text(head + "a\tdyno.tdms\tmic\tsound_pressure\tpressure_bar\t1\tpressure_bar\n")
    assert main(["check-config", "c.yaml"]) == 0
    assert "with its mode, models and recording sheets" in capsys.readouterr().out
