"""``squeal-delay coupled-orbit`` and ``coupled-orbit-branch`` as a user runs them: a user's own three-DOF pad model
whose matrices scipy.io.mmwrite wrote, against a long run of ``coupled-simulate`` (RK6) of the same file; the bundled
Hoffmann model's keys in every format; and the mistakes a user makes, each named with exit status 2 and no file left
behind."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.io
import yaml
from cli_runs import in_process

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent / "squeal-delay"
HOFFMANN = ROOT / "config" / "coupled" / "hoffmann_2dof.yaml"


def run(*args, cwd, real=False):
    """The command through the console script (``real``) or its main in this process (tests/cli_runs.py)."""
    if not real:
        return in_process(args, cwd)
    return subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)


@pytest.fixture(scope="module")
def pad3(tmp_path_factory):
    """A slider on a pressed pad that may tilt: three DOF, one contact, K_f = k_f e_slide e_press^T."""
    folder = tmp_path_factory.mktemp("pad3")
    k = np.array([[1e7, 2e6, 0.0], [2e6, 1.3e7, 5e5], [0.0, 5e5, 2e7]])
    kf = np.zeros((3, 3))
    kf[0, 1] = 1e7
    for name, a in (("M", np.diag([1.0, 1.0, 0.5])), ("C", np.diag([20.0, 20.0, 15.0])), ("K", k), ("Kf", kf)):
        scipy.io.mmwrite(folder / f"{name}.mtx", a)
    model = {"dof_names": ["slide", "press", "tilt"], "mass_kg": "M.mtx", "damping_N_s_per_m": "C.mtx",
             "stiffness_N_per_m": "K.mtx",
             "friction": {"coupling_N_per_m": "Kf.mtx", "coefficient": 0.3, "delayed_fraction": 0.5},
             "contacts": [{"name": "pad", "normal": "press", "tangential": "slide", "stiffness_N_per_m": 1e7,
                           "preload_N": 80.0}]}  # fmt: skip
    (folder / "pad3.yaml").write_text(yaml.safe_dump(model))
    return folder


def test_a_users_three_dof_orbit_is_the_cycle_coupled_simulate_settles_on(pad3):
    orbit = run("coupled-orbit", "pad3.yaml", "--delay-s", "1.2e-4", "--format", "json", "--waveform", "wave.csv",
                cwd=pad3, real=True)  # fmt: skip
    assert orbit.returncode == 0, orbit.stderr
    o = json.loads(orbit.stdout)
    assert o["status"] == "orbit" and o["stable"] and o["trivial_multiplier_error"] < 1e-6
    sim = run("coupled-simulate", "pad3.yaml", "--delay-s", "1.2e-4", "--duration-s", "3", "--contact-separation",
              "--initial-displacement-m", "0,2e-5,0", "--impulse-amplitude-N", "0", "--dt-s", "2.5e-6", "--scheme",
              "rk6", "--out", "run.parquet", cwd=pad3)  # fmt: skip
    assert sim.returncode == 0, sim.stderr
    d = pd.read_parquet(pad3 / "run.parquet")
    whole = d[d["t_s"] > d["t_s"].iloc[-1] - 19 / o["freq_hz"]]  # 19 whole periods
    for name in ("slide", "press", "tilt"):
        assert o["amplitude_m"][name] == pytest.approx(0.5 * np.ptp(whole[f"x_{name}_m"]), rel=1e-4)
        assert o["x_max_m"][name] == pytest.approx(whole[f"x_{name}_m"].max(), rel=1e-4)
    opened = float((whole["normal_force_pad_N"] == 0.0).mean())
    assert o["open_fraction"]["pad"] == pytest.approx(opened, abs=1e-3)
    wave = pd.read_csv(pad3 / "wave.csv")
    assert list(wave.columns) == ["t_s", "x_slide_m", "x_press_m", "x_tilt_m"]
    assert wave["t_s"].iloc[-1] < 1 / o["freq_hz"] and wave["x_press_m"].max() == pytest.approx(o["x_max_m"]["press"])


def test_the_orbit_keys_in_every_format(tmp_path):
    table = run("coupled-orbit", HOFFMANN, "--delay-s", "1e-4", cwd=tmp_path)
    csv = run("coupled-orbit", HOFFMANN, "--delay-s", "1e-4", "--format", "csv", cwd=tmp_path)
    js = run("coupled-orbit", HOFFMANN, "--delay-s", "1e-4", "--format", "json", cwd=tmp_path)
    assert table.returncode == csv.returncode == js.returncode == 0, table.stderr + csv.stderr + js.stderr
    o = json.loads(js.stdout)
    row = dict(zip(*[line.split(",") for line in csv.stdout.splitlines()]))
    for key in ("status", "delay_s", "unstable_roots", "period_s", "freq_hz", "floquet_max_abs",
                "trivial_multiplier_error", "stable"):  # fmt: skip
        assert key in o and key in row
    for name in ("tangential", "normal"):
        assert float(row[f"amplitude_{name}_m"]) == o["amplitude_m"][name]
        assert float(row[f"x_min_{name}_m"]) == o["x_min_m"][name]
    assert float(row["open_fraction_belt"]) == o["open_fraction"]["belt"]
    assert f"{o['freq_hz']:.10g} Hz" in table.stdout and "contact belt open" in table.stdout
    stable = run("coupled-orbit", HOFFMANN, "--delay-s", "3e-6", "--format", "json", cwd=tmp_path)
    assert json.loads(stable.stdout)["status"] == "no_orbit_equilibrium_stable"  # below the 6.7 us delay margin


def test_the_friction_branch_in_csv(tmp_path):
    proc = run("coupled-orbit-branch", HOFFMANN, "--friction-from", "0", "--friction-to", "0.6", "--delay-s", "1e-4",
               "--points", "12", cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    rows = [line for line in lines if not line.startswith("#")]
    assert rows[0].split(",")[:3] == ["branch", "delay_s", "friction_coefficient"] and len(rows) == 13
    assert any(line.startswith("#   fold:") for line in lines)


@pytest.mark.parametrize(
    ("args", "option", "said"),
    [
        (["coupled-orbit", "{model}", "--delay-s", "0"], "--delay-s", "> 0"),
        (["coupled-orbit", "{model}", "--delay-s", "1"], "--delay-s", "periods"),
        (["coupled-orbit", "{model}", "--delay-s", "nan"], "--delay-s", ""),
        (["coupled-orbit", "{plain}", "--delay-s", "1e-4"], "MODEL", "names no contacts"),
        (["coupled-orbit", "missing.yaml", "--delay-s", "1e-4"], "MODEL", "missing.yaml"),
        (["coupled-orbit", "{model}", "--delay-s", "1e-4", "--waveform", "w.txt"], "--waveform", ".csv"),
        (["coupled-orbit", "{model}", "--delay-s", "3e-6", "--waveform", "w.csv"], "--waveform", "no orbit"),
        (["coupled-orbit-branch", "{model}"], "--delay-from-s", "either"),
        (["coupled-orbit-branch", "{model}", "--friction-from", "0", "--friction-to", "0.6"], "--delay-s", "delay"),
        (["coupled-orbit-branch", "{model}", "--friction-from", "0.4", "--friction-to", "0.6", "--delay-s", "1e-4"],
         "--friction-from", "own mu"),
        (["coupled-orbit-branch", "{model}", "--delay-from-s", "2e-4", "--delay-to-s", "1e-4"], "--delay-to-s", ""),
    ],
)  # fmt: skip
def test_a_users_mistake_is_named_with_status_2(tmp_path, args, option, said):
    plain = yaml.safe_load(HOFFMANN.read_text())
    del plain["contacts"]
    (tmp_path / "plain.yaml").write_text(yaml.safe_dump(plain))
    args = [a.format(model=HOFFMANN, plain="plain.yaml") for a in args]
    proc = run(*args, cwd=tmp_path)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert option in proc.stderr and said in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not list(tmp_path.glob("w.*"))
