"""The Snakemake workflow: config validation stops bad runs before any job, and the targets resolve."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
sys.path.insert(0, str(ROOT / "tests"))

from snakemake_runs import SnakemakeRuns  # noqa: E402

_RUNS: SnakemakeRuns | None = None


def copy_workflow(dest: Path) -> Path:
    """A copy in ``dest`` of what the workflow needs, so nothing is written into the checkout."""
    for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, dest / name)
    return dest


@pytest.fixture
def workdir(tmp_path):
    return copy_workflow(tmp_path)


@pytest.fixture(scope="module", autouse=True)
def snakemake_runs():
    """The module's Snakemake runs, in one process (tests/snakemake_runs.py)."""
    global _RUNS
    _RUNS = SnakemakeRuns()
    yield _RUNS
    _RUNS.close()


def snakemake(workdir, *args, env=None):
    """``snakemake --cores 1 ARGS`` in ``workdir``: its exit status, and all it printed as ``stderr``."""
    return _RUNS.run(workdir, *args, env=env)


def config_text(overrides) -> str:
    """The bundled config with dotted keys overridden, as YAML."""
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for dotted, value in overrides.items():
        *parents, key = dotted.split(".")
        node = config
        for p in parents:
            node = node.setdefault(p, {})
        node[key] = value
    return yaml.safe_dump(config)


def write_config(workdir, overrides, name="bad.yaml"):
    path = workdir / name
    path.write_text(config_text(overrides))
    return path


def test_a_number_yaml_reads_as_text_is_taken_as_the_number(workdir):
    """YAML 1.1 reads 3e7 (no decimal point) as text; the schema says number, so it is read as 3e7."""
    config = workdir / "mine.yaml"
    config.write_text("mode:\n  coupling_per_s2: 4e7\n")
    proc = snakemake(workdir, "table1", "--configfile", str(config))
    assert proc.returncode == 0, proc.stderr[-2000:]
    summary = json.loads((workdir / "results/tables/table1_stability.json").read_text())
    assert summary["mode"]["coupling_per_s2"] == 4e7


def test_a_table_records_the_values_it_was_made_with(workdir):
    """Each CSV table has its companion <name>.csv.json: the rule, and every value of its spec with all digits."""
    from squeal_delay.io import read_metadata

    proc = snakemake(workdir, "table1", "--config", "mode={coupling_per_s2: 31234567.89012}")
    assert proc.returncode == 0, proc.stderr[-2000:]
    record = read_metadata(workdir / "results/tables/table1_stability.csv")
    assert record["rule"] == "stability_table"
    assert record["parameters"]["mode"] == {
        "natural_frequency_hz": 1500.0,
        "damping_ratio": 0.005,
        "coupling_per_s2": 31234567.89012,
    }
    assert record["parameters"]["stability"]["tau_max_s"] == 0.0035  # the config's value
    assert "library" not in record["parameters"]
    for name in ("table1_vs_paper.csv", "rekasius_pairs_vs_paper.csv"):
        assert read_metadata(workdir / "results/tables" / name)["rule"] == "table1_vs_paper"


def test_defaults_fill_a_partial_config(workdir):
    (workdir / "config" / "config.yaml").write_text("mode:\n  natural_frequency_hz: 1800.0\n")
    proc = snakemake(workdir, "-n", "table1")
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_table1_target_runs(workdir):
    proc = snakemake(workdir, "table1")
    assert proc.returncode == 0, proc.stderr[-2000:]
    header = (workdir / "results/tables/table1_stability.csv").read_text().splitlines()[0]
    assert header == "tau_s,omega_rad_s,freq_hz,rekasius_T,root_tendency,unstable_before,unstable_after"
    assert (workdir / "results/tables/table1_vs_paper.csv").exists()
    assert not (workdir / "results/report").exists()


FIGURE_TARGETS = {
    "fig07": {"sweep", "fig07"},
    "fig08": {"sweep", "fig08"},
    "fig09": {"sweep", "fig09"},
    "fig10": {"sweep", "fig10"},
    "fig14": {"onset_frequency_vs_delay", "stability_table", "sim_vs_roots", "fig14"},
    "fig12": {"simulate_linear", "fig12"},
    "fig13": {"simulate_linear", "fig13"},
    "fig16": {"simulate_contact", "fig16"},
    "fig17": {"amplitude_vs_preload", "fig17"},
    "fig19": {"fig19"},
    "fig20": {"simulate_disappearance", "disappearance_prediction", "fig20"},
    "fig_delay_rising": {"simulate_delay_rising", "fig_delay_rising"},
    "fig21": {"fig21"},
    "fig22": {"simulate_disappearance", "tf_metrics_simulation", "fig22"},
    "fig23": {"tf_metrics_signal", "fig23"},
    "map_amplitude": {"map_plan", "map_shard", "map_gather", "map_amplitude"},
    "map_frequency": {"map_plan", "map_shard", "map_gather", "map_frequency"},
    "chart_tau_coupling": {"stability_chart", "chart_tau_coupling"},
    "chart_tau_frequency": {"stability_chart", "chart_tau_frequency"},
    "fig_unstable_count": {"stability_scan", "stability_table", "fig_unstable_count"},
    "fig_campaign": {"campaign_stand_in", "recording_events", "campaign_events", "fig_campaign"},
    "fig_campaign_drops": {"campaign_stand_in", "recording_events", "campaign_events", "fig_campaign_drops"},
    "fig_noise_matrix": {
        "campaign_stand_in",
        "recording_applications",
        "campaign_applications",
        "campaign_occurrence",
        "fig_noise_matrix",
    },
    "fig_occurrence": {
        "campaign_stand_in",
        "recording_applications",
        "campaign_applications",
        "campaign_occurrence",
        "fig_occurrence",
    },
    "fig_orbit_delay": {"orbit_branch_delay", "orbit_checks", "fig_orbit_delay"},
    "fig_orbit_coupling": {"orbit_branch_coupling", "orbit_checks", "fig_orbit_coupling"},
    "fig_map_orbits": {
        "map_plan",
        "map_shard",
        "map_gather",
        "map_orbit_shard",
        "map_band_edges",
        "map_orbits",
        "fig_map_orbits",
    },
}


def planned_rules(output: str) -> set[str]:
    """Rule names in the job table of a dry run."""
    rules = set()
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job") and ":" not in parts[0]:
            rules.add(parts[0])
    return rules


def dry_runs(folder, runs: list[list[str]]) -> list[dict]:
    """Dry runs all in one process (tests/dry_runs.py: Snakemake's own parser and API call, as ``snakemake -n``
    runs them; a dry run writes only .snakemake/): for each, {"ok": it succeeded, "text": what it printed}."""
    proc = subprocess.run([sys.executable, str(ROOT / "tests" / "dry_runs.py")], cwd=folder,
                          input=json.dumps(runs), capture_output=True, text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    """Every dry run of this module in one copy and one process: the figure targets', the full build's, the
    coupled stage's (:data:`COUPLED_PLANS`), the other plans (:data:`PLANS`) and the refusals (:data:`REFUSALS`,
    each with the files it reads), by name."""
    d = copy_workflow(tmp_path_factory.mktemp("plans"))
    runs = {t: [t] for t in [*sorted(FIGURE_TARGETS), "all"]} | COUPLED_PLANS
    for name, (files, args, _) in (PLANS | REFUSALS).items():
        for rel, text in files.items():
            (d / rel).parent.mkdir(parents=True, exist_ok=True)
            (d / rel).write_text(text)
        runs[name] = args
    assert not (d / "results").exists()
    made = dict(zip(runs, dry_runs(d, list(runs.values()))))
    assert not (d / "results").exists()  # no refusal ran a job, and no plan either
    return made


def planned_jobs(output: str) -> list[tuple[str, dict]]:
    """(rule, wildcards) of every job a dry run lists."""
    jobs, rule = [], None
    for line in output.splitlines():
        head = line.strip()
        if head.startswith(("rule ", "localrule ")) and head.endswith(":"):
            rule = head.split()[1][:-1]
            jobs.append((rule, {}))
        elif head.startswith("wildcards:") and jobs:
            jobs[-1][1].update(dict(p.strip().split("=", 1) for p in head[len("wildcards:") :].split(",")))
    return jobs


def test_the_full_build_runs_contact_rules_only_for_models_with_contacts(plans):
    """The maps and limit cycles need contacts: the full build plans them for the bundled model that names its
    contacts and no other (a record's wildcard left open once asked for every model's)."""
    result = plans["all"]
    assert result["ok"], result["text"][-2000:]
    contact_rules = ("coupled_map", "coupled_orbit")
    models = {w["model"] for rule, w in planned_jobs(result["text"]) if rule.startswith(contact_rules)}
    assert models == {"hoffmann_2dof"}


@pytest.mark.parametrize("target", sorted(FIGURE_TARGETS))
def test_each_figure_target_plans_just_what_it_needs(plans, target):
    result = plans[target]
    assert result["ok"], result["text"][-2000:]
    assert planned_rules(result["text"]) == FIGURE_TARGETS[target]


@pytest.mark.parametrize("target", ["fig09", "chart_tau_frequency", "fig16", "fig23"])
def test_a_figure_target_builds_alone_from_a_clean_tree(workdir, target):
    proc = snakemake(workdir, target)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (workdir / f"results/figures/{target}.png").stat().st_size > 10_000
    assert not (workdir / "results/report").exists()


def test_jobs_in_warm_workers_write_what_jobs_in_processes_of_their_own_write(tmp_path):
    """Tables, figures and a notebook, built once with every job in a process of its own and once in warm workers
    (squeal_delay.pipeline.warm; its kernels too, pipeline.kernel), more jobs than a worker serves before it makes
    its imports: the same files, byte for byte. (The reproducibility check builds everything twice in warm
    workers; the SLURM tests and its command-line check compare the maps, the campaign's events and the sweep,
    chart and map figures with processes of their own.)"""
    targets = ["results/notebooks/stability.ipynb", "results/modes/paper/chart.png"]
    built = {}
    for switch in ("0", "1"):
        (work := tmp_path / f"warm_{switch}").mkdir()
        copy_workflow(work)
        proc = snakemake(work, *targets, env={"SQUEAL_DELAY_WARM": switch})
        assert proc.returncode == 0, proc.stderr[-3000:]
        results = work / "results"
        built[switch] = {
            p.relative_to(results).as_posix(): p.read_bytes()
            for p in sorted(results.rglob("*"))
            if p.is_file() and "logs" not in p.relative_to(results).parts
        }
    assert built["0"] == built["1"]
    assert len(built["1"]) >= 15 and any(name.endswith(".ipynb") for name in built["1"])


def test_sweep_file_columns(workdir):
    proc = snakemake(workdir, "results/sweeps/min_delay_vs_coupling.csv")
    assert proc.returncode == 0, proc.stderr[-2000:]
    lines = (workdir / "results/sweeps/min_delay_vs_coupling.csv").read_text().splitlines()
    assert lines[0] == "coupling,min_delay_s,onset_freq_hz"
    first, last = lines[1].split(","), lines[-1].split(",")
    assert first[1:] == ["inf", ""]  # k_n = 5e5 lies below the no-crossing boundary
    assert last[1:] == ["0.0", ""]  # k_n = 1.2e8 > omega_n^2: unstable at tau = 0
    assert len(lines) == 2002


# --- overrides on the command line (README: "Your own parameters") -------------------------------------------

README_OVERRIDE = "mode={natural_frequency_hz: 1800.0, damping_ratio: 0.01, coupling_per_s2: 5.0e+7}"


def test_the_readme_override_builds_table1_for_that_mode(workdir):
    """Snakemake hands --config values over as text; they are read by the schema's types. The table built for
    the overridden mode equals the library's for that mode, and the scorecard's paper claims become N/A."""
    from squeal_delay.model.mode import ModeParameters
    from squeal_delay.stability.direct import analyse

    proc = snakemake(workdir, "table1", "--config", README_OVERRIDE)
    assert proc.returncode == 0, proc.stderr[-3000:]
    lines = (workdir / "results/tables/table1_stability.csv").read_text().splitlines()
    expected = analyse(ModeParameters(1800.0, 0.01, 5e7), 0.0035).crossings
    assert len(lines) - 1 == len(expected) > 0
    for line, crossing in zip(lines[1:], expected):
        tau, omega, _, _, rt, before, after = line.split(",")
        assert float(tau) == crossing.delay_s and float(omega) == crossing.omega_rad_s
        assert (int(rt), int(before), int(after)) == (
            crossing.root_tendency,
            crossing.unstable_before,
            crossing.unstable_after,
        )


def test_a_delay_of_eleven_digits_is_simulated_at_exactly_that_delay(workdir):
    """File names carry run names, not values: near tau* = 0.000291363 s the 7th digit decides the side of the
    crossing, and the old ``linear_tau{delay:g}`` names kept only six."""
    import pyarrow.parquet as pq

    from squeal_delay.model.mode import PAPER_MODE
    from squeal_delay.simulation.inputs import Excitation
    from squeal_delay.simulation.simulate import simulate

    delay = 0.00029123456
    proc = snakemake(
        workdir,
        "fig12",
        "--config",
        f"simulation={{linear: {{unstable_delays_s: [{delay!r}], duration_s: 0.25}}}}",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    path = workdir / "results/simulations/linear_unstable_1.parquet"
    meta = json.loads(pq.ParquetFile(path).schema_arrow.metadata[b"squeal_delay"])
    assert meta["run"] == "unstable_1" and meta["parameters"]["delay_s"] == delay
    x = pq.read_table(path).column("x_m").to_numpy()
    pulse = Excitation(100.0, 0.01, 1e-4)  # the config's excitation
    exact = simulate(PAPER_MODE, delay, 0.25, 1e-5, "hermite", pulse).x_m
    rounded = simulate(PAPER_MODE, float(f"{delay:g}"), 0.25, 1e-5, "hermite", pulse).x_m
    assert np.array_equal(x, exact)
    assert not np.array_equal(x, rounded)


def test_a_preload_of_1e_5_newton_builds_and_is_used(workdir):
    """A preload under 1e-4 N formatted as ``1e-05``, which the old file-name pattern refused."""
    import pyarrow.parquet as pq

    proc = snakemake(
        workdir,
        "fig16",
        "--config",
        "simulation={contact: {normal_force_N: 1.0e-5, duration_s: 0.05}}",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    path = workdir / "results/simulations/contact.parquet"
    meta = json.loads(pq.ParquetFile(path).schema_arrow.metadata[b"squeal_delay"])
    assert meta["parameters"]["contact"]["normal_force_N"] == 1e-5
    normal = pq.read_table(path).column("normal_force_N").to_numpy()
    assert normal[0] == 1e-5  # at rest, N = N0 exactly


# --- the mode sheet ----------------------------------------------------------------------------------------------

SHEET_HEADER = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\tlabel\n"


def test_the_modes_target_builds_every_mode(workdir):
    sheet = workdir / "brake.tsv"
    sheet.write_text(SHEET_HEADER + "m1\t2100.0\t0.004\t4.0e+7\tfirst\nm2\t900.0\t0.02\t1.0e+6\tsecond\n")
    proc = snakemake(workdir, "modes", "--config", f"mode_sheet={sheet}")
    assert proc.returncode == 0, proc.stderr[-3000:]
    table = (workdir / "results/modes/propensity.csv").read_text().splitlines()
    assert table[0] == (
        "mode,label,natural_frequency_hz,damping_ratio,coupling_per_s2,regime,min_delay_s,onset_freq_hz,"
        "unstable_at_zero_delay"
    )
    assert [row.split(",")[0] for row in table[1:]] == ["m1", "m2"]
    assert table[2].split(",")[5:] == ["delay_independent", "inf", "", "false"]
    for mode in ("m1", "m2"):
        assert (workdir / f"results/modes/{mode}/chart.png").stat().st_size > 10_000
        header = (workdir / f"results/modes/{mode}/stability.csv").read_text().splitlines()[0]
        assert header == "tau_s,omega_rad_s,freq_hz,rekasius_T,root_tendency,unstable_before,unstable_after"
    assert not (workdir / "results/report").exists()


HOSTILE_LABEL = "<script>alert(1)</script> <img src=x onerror=alert(1)> $\\frac{1$ **bold**"


def test_a_label_with_html_shows_as_text(workdir):
    """A user's label reaches the notebook (HTML) and two figure titles (matplotlib): escaped in both."""
    config = write_config(workdir, {"timefreq.signal.label": HOSTILE_LABEL})
    proc = snakemake(workdir, "results/notebooks/timefrequency.ipynb", "--configfile", str(config))
    assert proc.returncode == 0, proc.stderr[-3000:]
    notebook = json.loads((workdir / "results/notebooks/timefrequency.ipynb").read_text())
    shown = "".join(
        "".join(out.get("data", {}).get("text/html", ""))
        for cell in notebook["cells"]
        for out in cell.get("outputs", [])
    )
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in shown and "&lt;img src=x" in shown
    assert "<script>" not in shown and "<img src=x" not in shown
    for fig in ("fig21", "fig23"):
        assert (workdir / f"results/figures/{fig}.png").stat().st_size > 10_000


def test_a_damaged_intermediate_is_rebuilt_not_trusted(workdir):
    """A table cut short after it was built (a copy, a full disk) is removed at the next run and rebuilt."""
    assert snakemake(workdir, "table1").returncode == 0
    table = workdir / "results/tables/table1_stability.csv"
    whole = table.read_bytes()
    table.write_bytes(whole[: whole.rindex(b"\n", 0, len(whole) // 2) + 4])  # cut three characters into a row
    dry = snakemake(workdir, "-n", "table1")
    assert "table1_stability.csv is damaged" in dry.stdout + dry.stderr and table.exists()  # a dry run only names it
    proc = snakemake(workdir, "table1")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "removed, so that its rule rebuilds it" in proc.stdout + proc.stderr
    assert table.read_bytes() == whole
    # a folder where the table belongs (rm; mkdir) is not taken for the table: an empty one is replaced, a full one
    # stops the run before any job, naming it, and nothing in it is deleted
    table.unlink()
    table.mkdir()
    dry = snakemake(workdir, "-n", "table1")
    assert "a folder where the pipeline writes a file" in dry.stdout + dry.stderr and table.is_dir()
    proc = snakemake(workdir, "table1")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert table.is_file() and table.read_bytes() == whole
    table.unlink()
    table.mkdir()
    (table / "mine.txt").write_text("keep me")
    proc = snakemake(workdir, "table1")
    assert proc.returncode != 0 and "is a folder, with files in it" in proc.stdout + proc.stderr
    assert (table / "mine.txt").read_text() == "keep me"


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A copy with the stand-in campaign's events and the stand-in noise test's occurrence built, in one run (they
    share the stand-in files)."""
    d = copy_workflow(tmp_path_factory.mktemp("campaign"))
    proc = snakemake(d, "results/recordings/events.csv", "results/campaign/occurrence.csv")
    assert proc.returncode == 0, proc.stderr[-2000:]
    return d


def test_the_stand_in_campaign_builds_with_its_events(campaign):
    """Each record's events are the ones its recipe states (at their bounded frequencies), in record order."""
    import csv

    from squeal_delay.campaign.recordings import STAND_IN_CAMPAIGN

    with open(campaign / "results/recordings/events.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    found = [(r["recording"], round(float(r["center_freq_hz"]))) for r in rows]
    stated = [(name, round(e.f_bounded_hz)) for name, *_, spec in STAND_IN_CAMPAIGN for e in spec.events]
    assert found == stated and len(found) == 5
    assert all(r["mode"] for r in rows)  # each matched to a mode of the bundled mode sheet


def test_the_stand_in_noise_test_builds_its_applications_and_occurrence(campaign):
    """The three J2521-like sections through the pipeline: every application of the recipe, its class, and the
    occurrence; each squeal matched to a mode or not by the 10 % tolerance of the config."""
    import csv

    from squeal_delay.campaign.j2521 import SECTIONS

    workdir = campaign
    with open(workdir / "results/campaign/applications.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["recording"] for r in rows] == [s[0] for s in SECTIONS for _ in s[6]]
    want = {"squeal": "squeal", "soft_squeal": "quiet", "moan": "low_frequency", "brush": "broadband"}
    want |= {"voice": "broadband", "silent": "quiet"}
    assert [r["class"] for r in rows] == [want[sound] for s in SECTIONS for sound, *_ in s[6]]
    for r in rows:
        if r["squeal"] == "true":
            onset, f = float(r["mode_onset_freq_hz"]), float(r["freq_hz"])
            assert (r["mode_matched"] == "true") == (abs(f - onset) <= 0.1 * onset), r
        else:
            assert r["mode"] == "" and r["mode_matched"] == ""
    with open(workdir / "results/campaign/occurrence.csv", newline="") as handle:
        overall = next(csv.DictReader(handle))
    assert (overall["scope"], overall["applications"], overall["squeals"]) == ("overall", "16", "7")
    assert float(overall["occurrence_percent"]) == 43.75


def test_the_workflow_catalog_finds_its_usage_files():
    """The Snakemake workflow catalog's "standardized usage" needs .snakemake-workflow-catalog.yml (its keys) and
    config/README.md; min_version is set, below the pinned Snakemake."""
    import re

    from packaging.version import Version

    catalog = yaml.safe_load((ROOT / ".snakemake-workflow-catalog.yml").read_text())
    usage = catalog["usage"]
    assert set(usage) == {"mandatory-flags", "software-stack-deployment", "report"}
    assert {"desc", "flags"} == set(usage["mandatory-flags"])
    assert usage["software-stack-deployment"]["conda"] is True and usage["report"] is True
    assert (ROOT / "config" / "README.md").is_file()
    (minimum,) = re.findall(r'^min_version\("([0-9.]+)"\)$', (ROOT / "Snakefile").read_text(), flags=re.M)
    pinned = re.search(r"^snakemake==(\S+)$", (ROOT / "envs" / "requirements.txt").read_text(), flags=re.M)[1]
    assert Version(minimum) <= Version(pinned)


# --- coupled models ----------------------------------------------------------------------------------------------


def test_the_coupled_target_builds_a_users_model_as_the_command_line_analyses_it(workdir):
    """A model of the user's own, its matrices written by scipy.io.mmwrite, through a models sheet: the pipeline's
    crossing table is the one `squeal-delay coupled-stability` prints, and its row in the summary table carries
    the same delay margin."""
    import scipy.io

    folder = workdir / "mine"
    folder.mkdir()
    w = 2 * np.pi * np.array([1700.0, 2900.0])
    scipy.io.mmwrite(folder / "M.mtx", np.eye(2))
    scipy.io.mmwrite(folder / "C.mtx", np.diag(2 * 0.004 * w))
    scipy.io.mmwrite(folder / "K.mtx", np.array([[w[0] ** 2, 3.0e7], [3.0e7, w[1] ** 2]]))
    scipy.io.mmwrite(folder / "Kf.mtx", np.array([[0.0, 2.0e8], [5.0e7, 0.0]]))
    (folder / "pad.yaml").write_text(
        "dof_names: [disc, pad]\nmass_kg: M.mtx\ndamping_N_s_per_m: C.mtx\nstiffness_N_per_m: K.mtx\n"
        "friction: {coupling_N_per_m: Kf.mtx, coefficient: 0.35, delayed_fraction: 0.7}\n"
    )
    (workdir / "mine.tsv").write_text(
        "model\tfile\ttau_max_s\tfriction_from\tfriction_to\tcea_delays_s\tlabel\n"
        "pad\tmine/pad.yaml\t0.0012\t0\t0.7\t2e-4\ta disc mode and a pad mode <script>alert(1)</script>\n"
    )
    proc = snakemake(
        workdir,
        "coupled",
        "results/notebooks/coupled.ipynb",
        "--config",
        "coupled={sheet: mine.tsv, chart_friction_points: 12}",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    cli = subprocess.run(
        [str(SNAKEMAKE.parent / "squeal-delay"), "coupled-stability", "mine/pad.yaml", "--tau-max-s", "0.0012"]
        + ["--format", "csv"],
        cwd=workdir,
        capture_output=True,
        text=True,
    )
    assert cli.returncode == 0, cli.stderr
    assert (workdir / "results/coupled/pad/crossings.csv").read_text() == cli.stdout and cli.stdout.count("\n") > 3
    summary = json.loads((workdir / "results/coupled/pad/stability.json").read_text())
    row = (workdir / "results/coupled/models.csv").read_text().splitlines()
    assert row[1].startswith("pad,a disc mode and a pad mode <script>alert(1)</script>,2,0.35,0.7,")
    assert repr(summary["delay_margin_s"]) in row[1]
    for figure in ("cea", "chart", "onset_mode"):
        assert (workdir / f"results/coupled/pad/{figure}.png").stat().st_size > 10_000
    assert not list((workdir / "results/coupled").glob("paper_mode"))  # only the sheet's models
    notebook = (workdir / "results/notebooks/coupled.ipynb").read_text()
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in notebook and "<script>alert" not in notebook


@pytest.fixture(scope="module")
def hoffmann(tmp_path_factory):
    """A copy with the bundled Hoffmann model's runs and orbit branch built, in one run (the branch checks itself
    against the runs)."""
    d = copy_workflow(tmp_path_factory.mktemp("hoffmann"))
    proc = snakemake(d, "results/coupled/hoffmann_2dof/runs.png", "results/coupled/hoffmann_2dof/orbit_branch.png")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return d


def test_a_coupled_models_runs_grow_at_its_root_and_its_contact_bounds_them(hoffmann):
    """The bundled Hoffmann model's runs: the linear run's growth and pitch, fitted here, are the rightmost root that
    `squeal-delay coupled-roots` prints; with its belt contact the cycle settles and the contact opens."""
    from squeal_delay.io import read_columns
    from squeal_delay.signals.timefreq import fit_damped_sinusoid

    workdir = hoffmann
    roots = subprocess.run(
        [str(SNAKEMAKE.parent / "squeal-delay"), "coupled-roots", "config/coupled/hoffmann_2dof.yaml", "--delay-s",
         "1e-4", "--count", "1", "--format", "json"], cwd=workdir, capture_output=True, text=True,
    )  # fmt: skip
    assert roots.returncode == 0, roots.stderr
    root = json.loads(roots.stdout)[0]
    run = read_columns(workdir / "results/coupled/hoffmann_2dof/run_linear.parquet")
    late = run["t_s"] > run["t_s"][-1] - 0.1
    for dof in ("tangential", "normal"):
        growth, freq = fit_damped_sinusoid(run["t_s"][late], run[f"x_{dof}_m"][late])
        assert growth == pytest.approx(root["real"], rel=1e-3) and freq == pytest.approx(root["freq_hz"], rel=1e-5)
    bounded = read_columns(workdir / "results/coupled/hoffmann_2dof/run_contact.parquet")
    t, x = bounded["t_s"], bounded["x_normal_m"]
    last, before = np.abs(x[t > t[-1] - 0.1]).max(), np.abs(x[(t > t[-1] - 0.2) & (t <= t[-1] - 0.1)]).max()
    assert last == pytest.approx(before, rel=1e-3) and bounded["normal_force_belt_N"].min() == 0.0
    assert np.abs(x).max() < 1e-3 < np.abs(run["x_normal_m"]).max()
    summary = json.loads((workdir / "results/coupled/hoffmann_2dof/runs.json").read_text())
    assert summary["contact"]["settled"] and summary["contact"]["amplitude_m"]["normal"] == pytest.approx(last)


def test_a_coupled_models_limit_cycles_are_the_command_lines_and_its_runs(hoffmann):
    """The bundled Hoffmann model's orbit branch: its orbit at the run delay is the one `squeal-delay coupled-orbit`
    prints, the pipeline's own run with contact separation settles on it, and the branch through it is stable up to
    its band edge."""
    workdir = hoffmann
    cli = subprocess.run(
        [str(SNAKEMAKE.parent / "squeal-delay"), "coupled-orbit", "config/coupled/hoffmann_2dof.yaml", "--delay-s",
         "1e-4", "--format", "json"], cwd=workdir, capture_output=True, text=True,
    )  # fmt: skip
    assert cli.returncode == 0, cli.stderr
    summary = json.loads((workdir / "results/coupled/hoffmann_2dof/orbit_branch.json").read_text())
    assert summary["orbit"] == json.loads(cli.stdout)
    assert summary["run_check"]["peak_rel_error"] < 1e-3 and summary["run_check"]["pitch_rel_error"] < 1e-4
    through = [b for b in summary["branches"] if b["born_at_delay_s"] is None]
    assert (
        len(through) == 1 and through[0]["ends"] == "edge" and through[0]["stable_orbits"] >= through[0]["orbits"] - 1
    )
    edge = through[0]["band_edges_s"][0]
    assert summary["stable_delays_s"][1] < edge < 2 * summary["stable_delays_s"][1]
    from squeal_delay.io import read_csv_columns

    table = read_csv_columns(workdir / "results/coupled/hoffmann_2dof/orbit_branch.csv")
    assert list(table)[-3:] == ["amplitude_tangential_m", "amplitude_normal_m", "open_fraction_belt"]
    assert len(table["delay_s"]) == sum(b["orbits"] for b in summary["branches"])
    assert (workdir / "results/coupled/hoffmann_2dof/orbit_branch.png").stat().st_size > 10_000


#: Dry runs of the coupled stage's per-model figures (in :func:`plans`), and the rules each plans.
COUPLED_PLANS = {
    "coupled cea": ["results/coupled/hoffmann_2dof/cea.png"],
    "coupled runs": ["results/coupled/paper_mode/runs.png"],
    "coupled map": ["results/coupled/hoffmann_2dof/map_preload.png"],
    "coupled orbit": ["results/coupled/hoffmann_2dof/orbit_branch.png", "--forcerun", "coupled_orbit_branch_data"],
}


def test_a_coupled_figure_is_a_target_of_its_own(plans):
    for name in COUPLED_PLANS:
        assert plans[name]["ok"], (name, plans[name]["text"][-2000:])
    assert planned_rules(plans["coupled cea"]["text"]) == {"coupled_cea_data", "coupled_cea"}
    assert planned_rules(plans["coupled runs"]["text"]) == {"coupled_run", "coupled_run_summary", "coupled_runs"}
    assert planned_rules(plans["coupled map"]["text"]) == {
        "coupled_map_plan", "coupled_map_shard", "coupled_map_gather", "coupled_map"
    }  # fmt: skip
    assert {"coupled_orbit_branch_data", "coupled_orbit_branch"} <= planned_rules(plans["coupled orbit"]["text"]) <= {
        "coupled_run", "coupled_run_summary", "coupled_orbit_branch_data", "coupled_orbit_branch"
    }  # fmt: skip


# --- other plans, and the refusals before any job: dry runs in :func:`plans` ---------------------------------

#: name: (files written first, relative to the copy, arguments of the dry run, fragments its output holds)
PLANS = {
    "table1": ({}, ["table1"], ["stability_table", "table1_vs_paper"]),
    "mode chart": ({}, ["results/modes/paper/chart.png"], []),
    "shards": ({"shards.yaml": config_text({"maps.shards": 7})}, ["map_amplitude", "--configfile", "shards.yaml"], []),
    "nested overrides": (
        {},
        ["fig12", "--config", "simulation={linear: {unstable_delays_s: [0.0003, 0.00031]}, dt_s: 1.0e-5}",
         "stability={scan_points: 11}"],
        ["linear_unstable_1.parquet", "linear_unstable_2.parquet"],
    ),
}  # fmt: skip


def test_the_table1_target_plans_only_what_it_needs(plans):
    text = plans["table1"]["text"]
    assert plans["table1"]["ok"] and "stability_table" in text and "table1_vs_paper" in text, text[-2000:]
    assert "notebook_stability" not in text and "stability_scan" not in text


def test_a_per_mode_file_is_a_target_of_its_own(plans):
    assert plans["mode chart"]["ok"], plans["mode chart"]["text"][-2000:]
    assert planned_rules(plans["mode chart"]["text"]) == {"mode_chart_data", "mode_chart"}


def test_the_map_is_split_into_the_configured_shards(plans):
    assert plans["shards"]["ok"], plans["shards"]["text"][-2000:]
    assert [rule for rule, _ in planned_jobs(plans["shards"]["text"])].count("map_shard") == 7


def test_nested_and_list_overrides_are_typed(plans):
    result = plans["nested overrides"]
    assert result["ok"], result["text"][-3000:]
    assert "linear_unstable_1.parquet" in result["text"] and "linear_unstable_2.parquet" in result["text"]


def _bad_configs() -> dict:
    cases = [
        ({"mode.natural_frequency_hz": -5.0}, ["mode.natural_frequency_hz", "1e-3 <= value"]),
        ({"mode.damping_ratio": -0.01}, ["mode.damping_ratio", "0 <= value"]),
        ({"mode.coupling_per_s2": "fast"}, ["mode.coupling_per_s2", "'fast' is not of type 'number'"]),
        ({"stability.tau_max_s": "long"}, ["stability.tau_max_s", "not of type 'number'"]),
        ({"stability.scan_points": 1}, ["stability.scan_points", "2..100000"]),
        ({"mode.natural_frequency": 1500.0}, ["'natural_frequency'", "under 'mode'", "natural_frequency_hz"]),
        ({"plots": {}}, ["'plots'", "allowed keys"]),
        # the sweeps' own checks
        ({"sweeps.coupling": {"start": 2.0, "stop": 1.0, "points": 10}}, ["'sweeps.coupling': start must be < stop"]),
        ({"sweeps.coupling": {"start": 0.0, "stop": 1.0, "points": 10, "spacing": "log"}}, ["log spacing"]),
        ({"sweeps.coupling": {"start": 1.0, "stop": 2.0, "points": 10, "spacing": "cubic"}},
         ["sweeps.coupling.spacing"]),
        ({"onset_vs_delay.stop_s": 0.0001}, ["'onset_vs_delay': start_s must be < stop_s"]),
    ]  # fmt: skip
    out = {}
    for i, (overrides, fragments) in enumerate(cases):
        name = f"bad_{i}.yaml"
        out[f"config {i}"] = ({name: config_text(overrides)}, ["--configfile", name], fragments)
    signals = [(None, "file not found"), ("t_s,v\n0,1\n0.001,nan\n", "NaN"), ("t_s,v\n0,1\n0.001,2\n", "shorter")]
    for i, (content, problem) in enumerate(signals):
        path = f"signal_{i}/my_signal.csv"
        files = {f"signal_{i}.yaml": config_text({"timefreq.signal.path": path, "timefreq.signal.column": "v"})}
        if content is not None:
            files[path] = content
        out[f"signal {i}"] = (files, ["--configfile", f"signal_{i}.yaml"], ["my_signal.csv", problem])
    return out


#: name: (files written first, arguments of the dry run, fragments its refusal names)
REFUSALS = _bad_configs() | {
    "override of text": (
        {},
        ["table1", "--config", "mode={natural_frequency_hz: fast}"],
        ["mode.natural_frequency_hz", "'fast' is not of type 'number'"],
    ),
    "override out of range": (
        {},
        ["table1", "--config", "stability={tau_max_s: -1}"],
        ["stability.tau_max_s", "0 < value <= 1"],
    ),
    "mode sheet": (
        {"brake.tsv": SHEET_HEADER + "m1\t2100.0\t-0.1\t4.0e+7\t\n"},
        ["--config", "mode_sheet=brake.tsv"],
        ["brake.tsv", "row 1", "'damping_ratio'"],
    ),
    "recording sheet, missing file": (
        {"rec_a.tsv": "recording\tpath\na\tnowhere.wav\n"},
        ["--config", "campaign={sheet: rec_a.tsv}"],
        ["campaign.sheet", "nowhere.wav: file not found"],
    ),
    "recording sheet, unknown mode": (
        {"rec_b.tsv": "recording\tpath\tmode\na\tconfig/config.yaml\tm9\n"},
        ["--config", "campaign={sheet: rec_b.tsv}"],
        ["'m9' is not a mode of the mode sheet"],
    ),
}


@pytest.mark.parametrize("name", sorted(REFUSALS))
def test_a_bad_config_or_sheet_stops_before_any_job_naming_it(plans, name):
    """Each is refused when the Snakefile is read, so before any job (the fixture checks no results/ was made;
    tests/test_hostile_input.py runs cases through the snakemake process itself, its exit status)."""
    result, (_, _, fragments) = plans[name], REFUSALS[name]
    message = result["text"]
    assert not result["ok"], message[-2000:]
    for fragment in fragments:
        assert fragment in message, (fragment, message[-2000:])
    assert "Traceback" not in message
    if name == "override of text":
        assert "write 3.0e+7" not in message  # the old hint for YAML's 3e7 read as text
