"""``squeal-delay coupled-simulate`` as a user runs it: a model file of one degree of freedom against ``simulate``,
a hidden two-mode model against the per-mode method of steps, the bundled Hoffmann model with its belt contact,
and the mistakes a user makes, each named with exit status 2 and no file left behind."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from cli_runs import in_process

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from method_of_steps import method_of_steps  # noqa: E402

from squeal_delay.io import read_metadata  # noqa: E402
from squeal_delay.model.mode import ModeParameters  # noqa: E402
from squeal_delay.simulation.inputs import Excitation  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent / "squeal-delay"
HOFFMANN = ROOT / "config" / "coupled" / "hoffmann_2dof.yaml"


def run(*args, cwd, real=False):
    """The command through the console script (``real``) or its main in this process (tests/cli_runs.py)."""
    if not real:
        return in_process(args, cwd)
    return subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=300)


def test_one_degree_of_freedom_writes_what_simulate_writes(tmp_path):
    w = 2 * math.pi * 1500.0
    model = {"dof_names": ["x"], "mass_kg": 1.0, "damping_N_s_per_m": 2 * 0.005 * w, "stiffness_N_per_m": w * w,
             "delayed_stiffness_N_per_m": 3.0e7}  # fmt: skip
    (tmp_path / "paper.yaml").write_text(yaml.safe_dump(model))
    paper = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling-per-s2", "3e7"]
    one = run("simulate", *paper, "--delay-s", "3e-4", "--duration-s", "0.2", "--out", "one.csv", cwd=tmp_path)
    many = run("coupled-simulate", "paper.yaml", "--delay-s", "3e-4", "--duration-s", "0.2", "--out", "many.csv",
               cwd=tmp_path, real=True)  # fmt: skip
    assert one.returncode == 0 and many.returncode == 0, one.stderr + many.stderr
    a, b = pd.read_csv(tmp_path / "one.csv"), pd.read_csv(tmp_path / "many.csv")
    assert list(b.columns) == ["t_s", "x_x_m", "v_x_m_s"]
    assert np.array_equal(a["t_s"], b["t_s"])
    assert np.abs(a["x_m"] - b["x_x_m"]).max() <= 1e-10 * np.abs(a["x_m"]).max()
    meta = read_metadata(tmp_path / "many.csv")
    assert meta["made_by"].endswith("coupled-simulate") and meta["parameters"]["delay_s"] == 3e-4
    assert meta["rows"] == len(b) and meta["dof_names"] == ["x"]


@pytest.mark.slow
def test_a_hidden_two_mode_model_is_the_modes_own_response(tmp_path):
    """Two modes of Eq. (1) behind transforms M = P Q, ...: x = Q^-1 y, each y by the one-mode method of steps."""
    modes = [(1500.0, 0.005, 3e7), (2400.0, 0.008, 6e7)]
    p = np.array([[1.0, 0.3], [-0.2, 0.9]])
    q = np.array([[0.8, -0.4], [0.5, 1.1]])
    w = np.array([2 * math.pi * f for f, _, _ in modes])
    c0 = np.diag([2 * z * wi for (_, z, _), wi in zip(modes, w)])
    model = {"dof_names": ["pad", "disc"], "mass_kg": (p @ q).tolist(), "damping_N_s_per_m": (p @ c0 @ q).tolist(),
             "stiffness_N_per_m": (p @ np.diag(w**2) @ q).tolist(),
             "delayed_stiffness_N_per_m": (p @ np.diag([3e7, 6e7]) @ q).tolist()}  # fmt: skip
    (tmp_path / "hidden.yaml").write_text(yaml.safe_dump(model))
    proc = run("coupled-simulate", "hidden.yaml", "--delay-s", "2e-4", "--duration-s", "0.05", "--dt-s", "2.5e-6",
               "--scheme", "rk6", "--impulse-dof", "disc", "--impulse-amplitude-N", "50", "--impulse-start-s", "0.002",
               "--impulse-width-s", "1e-4", "--out", "run.parquet", cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = pd.read_parquet(tmp_path / "run.parquet")
    times = out["t_s"].to_numpy()[::4]
    share = np.linalg.solve(p, np.array([0.0, 50.0]))
    ys = [
        method_of_steps(ModeParameters(*m), 2e-4, times, Excitation(share[i], 0.002, 1e-4)) for i, m in enumerate(modes)
    ]
    truth = np.linalg.solve(q, np.array(ys)).T
    got = out[["x_pad_m", "x_disc_m"]].to_numpy()[::4]
    # the rectangular pulse's edges on the step grid: the agreement is first order in the step there
    assert np.abs(got - truth).max() <= 1e-6 * np.abs(truth).max()


@pytest.mark.slow
def test_the_bundled_brake_model_squeals_into_a_cycle_its_belt_contact_bounds(tmp_path):
    args = ["coupled-simulate", HOFFMANN, "--delay-s", "1e-4", "--duration-s", "1.5", "--dt-s", "5e-6",
            "--impulse-dof", "normal"]  # fmt: skip
    bounded = run(*args, "--contact-separation", "--out", "bounded.parquet", cwd=tmp_path)
    linear = run(*args, "--out", "linear.parquet", cwd=tmp_path)
    assert bounded.returncode == 0 and linear.returncode == 0, bounded.stderr + linear.stderr
    assert "open: belt" in bounded.stdout
    b = pd.read_parquet(tmp_path / "bounded.parquet")
    assert list(b.columns) == ["t_s", "x_tangential_m", "x_normal_m", "v_tangential_m_s", "v_normal_m_s",
                               "normal_force_belt_N"]  # fmt: skip
    assert b["normal_force_belt_N"].min() == 0.0 and b["normal_force_belt_N"].iloc[0] == 100.0
    late = b[b["t_s"] > 1.4]["x_normal_m"].abs().max()
    earlier = b[(b["t_s"] > 1.3) & (b["t_s"] <= 1.4)]["x_normal_m"].abs().max()
    assert late == pytest.approx(earlier, rel=1e-4)  # settled (it takes about a second)
    lin = pd.read_parquet(tmp_path / "linear.parquet")
    assert lin["x_normal_m"].abs().max() > 10 * late  # the closed contact alone grows on
    assert "past 1 m" in linear.stderr and "past 1 m" not in bounded.stderr  # said, as simulate says it
    meta = read_metadata(tmp_path / "bounded.parquet")
    assert meta["contacts"] == ["belt"] and meta["max_abs_x_m"]["normal"] == pytest.approx(b["x_normal_m"].abs().max())


@pytest.mark.parametrize(
    "extra, option, said",
    [
        (["--impulse-dof", "wheel"], "--impulse-dof", "'wheel'"),
        (["--impulse-dof", "3"], "--impulse-dof", "1 .. 2"),
        (["--initial-displacement-m", "1e-6"], "--initial-displacement-m", "needs 2"),
        (["--initial-displacement-m", "1e-6,nan"], "--initial-displacement-m", "needs 2 finite"),
        (["--dt-s", "1e-3"], "--delay-s", "must be at least the time step"),
        (["--scheme", "rk6", "--history", "linear"], "--history", "quintic with scheme rk6"),
        (["--impulse-start-s", "0.5"], "--impulse-width-s", "must end within the run"),
        (["--delay-schedule", "0:1e-4,zz"], "--delay-schedule", ""),
    ],
)
def test_a_users_mistake_is_named_with_status_2(tmp_path, extra, option, said):
    proc = run("coupled-simulate", HOFFMANN, "--delay-s" if "--delay-schedule" not in extra else "--duration-s",
               *(["1e-4", "--duration-s", "0.1"] if "--delay-schedule" not in extra else ["0.1"]), *extra,
               "--out", "x.csv", cwd=tmp_path)  # fmt: skip
    assert proc.returncode == 2 and f"argument {option}" in proc.stderr and said in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "x.csv").exists()


def _hoffmann_with(tmp_path, contacts, friction=True):
    data = yaml.safe_load(HOFFMANN.read_text())
    data["contacts"] = contacts
    if not friction:
        f = data.pop("friction")
        data["delayed_stiffness_N_per_m"] = (0.15 * np.array(f["coupling_N_per_m"])).tolist()
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(data))
    return tmp_path / "m.yaml"


@pytest.mark.parametrize(
    "contacts, friction, said",
    [
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 2e7, "preload_N": 100.0}], True,
         "contacts: the contacts' kappa t n^T sum to 2e+07 at (1, 2)"),
        ([{"normal": "radial", "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": 100.0}], True,
         "contacts[1].normal: 'radial' is not a degree of freedom"),
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 1e7}], True,
         "contacts[1].preload_N: is missing"),
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": -5}], True,
         "contacts[1].preload_N: must be a finite number > 0"),
        ([{"normal": [0, 1, 0], "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": 1}], True,
         "contacts[1].normal: must be a degree of freedom's name or a vector of 2 numbers"),
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": 1,
           "spring_in_stiffness": "yes"}], True, "spring_in_stiffness: must be true or false"),
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": 1, "mu": 0.3}],
         True, "contacts[1].mu: unknown key"),
        ([{"normal": "normal", "tangential": "tangential", "stiffness_N_per_m": 1e7, "preload_N": 1}], False,
         "contacts need the model's friction"),
    ],
)  # fmt: skip
def test_a_model_files_contacts_are_checked_when_it_is_read(tmp_path, contacts, friction, said):
    path = _hoffmann_with(tmp_path, contacts, friction)
    for command in (["coupled-simulate", path, "--delay-s", "1e-4", "--duration-s", "0.01", "--out", "x.csv"],
                    ["coupled-stability", path, "--tau-max-s", "1e-3"]):  # fmt: skip
        proc = run(*command, cwd=tmp_path)
        assert proc.returncode == 2 and said in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
    assert not (tmp_path / "x.csv").exists()


def test_contact_separation_needs_contacts(tmp_path):
    proc = run("coupled-simulate", ROOT / "config/coupled/disc_4dof.yaml", "--delay-s", "1e-4", "--duration-s", "0.01",
               "--contact-separation", "--out", "x.csv", cwd=tmp_path)  # fmt: skip
    assert (
        proc.returncode == 2 and "argument --contact-separation" in proc.stderr and "names no contacts" in proc.stderr
    )
    assert "Traceback" not in proc.stderr and not (tmp_path / "x.csv").exists()
