"""The package as a user gets it: `python -m build` makes a wheel and an sdist from the tracked files, and the
wheel installs into a clean virtual environment (its dependencies from envs/constraints.txt) and runs.

The installed command is checked against the paper: its first crossing of Table 1 (tau = 0.000291 s,
1734.78 Hz, root tendency +1) at the paper's mode (f_n = 1500 Hz, zeta = 0.005, k_n = 3e7 1/s^2)."""

import csv
import io
import os
import shutil
import subprocess
import sys
import tarfile
import tomllib
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """The sdist and wheel built from a copy of the tracked files (the checkout itself is left untouched)."""
    src = tmp_path_factory.mktemp("source")
    tracked = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for name in filter(None, tracked.decode().split("\0")):
        if (ROOT / name).is_file():
            (src / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, src / name)
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(
        [sys.executable, "-m", "build", "--no-isolation", "--outdir", str(out), str(src)],
        capture_output=True,
        check=True,
    )
    (wheel,) = out.glob("*.whl")
    (sdist,) = out.glob("*.tar.gz")
    return wheel, sdist


def test_the_wheel_carries_the_licence_the_schemas_and_the_declared_metadata(dist):
    wheel, _ = dist
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        (meta_name,) = [n for n in names if n.endswith(".dist-info/METADATA")]
        meta = z.read(meta_name).decode()
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    for schema in ("config", "modes", "recordings"):
        assert f"squeal_delay/schemas/{schema}.schema.yaml" in names
    headers = [line for line in meta.splitlines() if ": " in line]
    assert "License-Expression: MIT" in headers and "License-File: LICENSE" in headers
    assert f"Version: {project['version']}" in headers
    requires = {line.split(": ", 1)[1] for line in headers if line.startswith("Requires-Dist: ")}
    assert set(project["dependencies"]) <= requires
    assert "squeal-delay = squeal_delay.cli.main:main" in z_read(wheel, ".dist-info/entry_points.txt")


def z_read(wheel, suffix):
    with zipfile.ZipFile(wheel) as z:
        (name,) = [n for n in z.namelist() if n.endswith(suffix)]
        return z.read(name).decode()


def test_the_sdist_holds_the_sources_licence_and_citation(dist):
    _, sdist = dist
    with tarfile.open(sdist) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    assert {
        "LICENSE",
        "pyproject.toml",
        "src/squeal_delay/cli/main.py",
        "src/squeal_delay/schemas/config.schema.yaml",
    } <= names
    assert "CITATION.cff" in names


def test_the_wheel_installs_into_a_clean_venv_and_computes_table1(dist, tmp_path):
    wheel, _ = dist
    env = tmp_path / "venv"
    venv.EnvBuilder(with_pip=False, clear=True).create(env)
    py = env / "bin" / "python"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",  # this pip installs into the clean venv (which ensurepip would give a pip of its own)
            str(py),
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "--no-compile",  # no .pyc of every dependency: a third of the install, and no part of what is tested
            str(wheel),
            "-c",
            str(ROOT / "envs" / "constraints.txt"),
        ],
        capture_output=True,
        check=True,
    )
    exe = env / "bin" / "squeal-delay"
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # the venv's own packages, not a checkout's
    version = subprocess.run([exe, "--version"], capture_output=True, text=True, check=True, cwd=tmp_path, env=clean)
    assert (
        version.stdout.strip()
        == "squeal-delay " + tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    )
    run = subprocess.run(
        [
            exe,
            "stability",
            "--natural-frequency-hz",
            "1500",
            "--damping-ratio",
            "0.005",
            "--coupling",
            "3e7",
            "--tau-max",
            "0.0005",
            "--format",
            "csv",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
        env=clean,
    )
    first = next(csv.DictReader(io.StringIO(run.stdout)))
    assert round(float(first["tau_s"]), 6) == 0.000291 and round(float(first["freq_hz"]), 2) == 1734.78
    assert first["root_tendency"] == "1"
    where = subprocess.run(
        [py, "-c", "import squeal_delay; print(squeal_delay.__file__)"],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
        env=clean,
    ).stdout
    assert str(env) in where  # the installed copy, not the checkout's sources


def test_the_citation_file_cites_the_software_as_the_work_and_the_paper_as_its_reference():
    import yaml

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert {"message", "title", "authors"} <= set(cff)
    assert cff["version"] == project["version"] and cff["license"] == project["license"] == "MIT"
    (paper,) = [r for r in cff["references"] if r["type"] == "article"]
    assert paper["title"] == "Stability analysis of a squealing vibration model with time delay"
    assert [a["family-names"] for a in paper["authors"]] == ["Chen", "Liu", "Jin", "Zhou"]
    assert (paper["journal"], paper["volume"], paper["start"], paper["end"], paper["year"]) == (
        "Journal of Sound and Vibration",
        311,
        516,
        536,
        2008,
    )
    assert "MIT License" in (ROOT / "LICENSE").read_text().splitlines()[0]
