"""The squeal-delay command line: outputs and the handling of a user's mistakes."""

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from squeal_delay.cli import main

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
    proc = subprocess.run([sys.executable, "-m", "squeal_delay.cli", *args], capture_output=True, text=True)
    assert proc.returncode == 2
    assert option in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_console_script_is_installed():
    script = Path(sys.executable).parent / "squeal-delay"
    proc = subprocess.run([str(script), "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.startswith("squeal-delay ")


def test_large_collocation_reports_progress():
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli", "roots", *PAPER_ARGS, "--delay", "0.05", "--count", "2"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0 and "collocation eigenproblem" in proc.stderr
