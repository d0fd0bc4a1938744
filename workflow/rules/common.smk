# Helpers shared by the rules: the typed specs (built once from the validated config), the mode sheet,
# the check of the measured signal, and the library's content hash.

import hashlib
import re
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.logging import logger

try:
    from squeal_delay.campaign.noise_test import open_noise_record
    from squeal_delay.orbits.coupled_points import check_orbit_delay
    from squeal_delay.simulation.coupled import check_run_step
    from squeal_delay.campaign.recordings import (
        read_recording_sheet,
        stand_in_recordings,
    )
    from squeal_delay.errors import (
        ConfigError,
        InputError,
        ModelSheetError,
        ModeSheetError,
        RecordingSheetError,
        SignalError,
    )
    from squeal_delay.pipeline.captions import read_captions
    from squeal_delay.yamlfile import read_config_file
    from squeal_delay.pipeline.integrity import damaged_files, unwritable_folders
    from squeal_delay.io import companion_json, input_file_problem
    from squeal_delay.model.sheet import read_model_sheet
    from squeal_delay.pipeline.layout import RESULTS
    from squeal_delay.stability.modesheet import (
        MAX_PIPELINE_MODES,
        read_mode_sheet,
    )
    from squeal_delay.pipeline.specs import CHARTS, build_specs
    from squeal_delay.signals.readers import probe_recording
    from squeal_delay.signals.timefreq import check_spectrogram_size
except ImportError as err:
    raise WorkflowError(
        f"the squeal_delay package is not importable here ({err}); run `make setup` and use .venv/bin/snakemake"
    ) from None

CONDA_ENV = "../../envs/squeal-delay.yaml"

for (
    _configfile
) in (
    workflow.configfiles
):  # what YAML would get silently wrong (a key twice, 01500 as octal)
    try:
        read_config_file(_configfile)
    except ConfigError as err:
        raise WorkflowError(f"Invalid configuration: {err}") from None

try:
    SPECS = build_specs(config)
except ConfigError as err:
    raise WorkflowError(f"Invalid configuration: {err}") from None
# the rest of the workflow (and --report) sees the coerced, completed configuration
config.clear()
config.update(SPECS.config)

try:
    MODE_SHEET = read_mode_sheet(SPECS.mode_sheet.path)
except ModeSheetError as err:
    raise WorkflowError(f"Invalid configuration: mode_sheet: {err}") from None
if len(MODE_SHEET) > MAX_PIPELINE_MODES:
    raise WorkflowError(
        f"Invalid configuration: mode_sheet: {SPECS.mode_sheet.path}: {len(MODE_SHEET)} modes, more than the "
        f"{MAX_PIPELINE_MODES} the pipeline analyses (three jobs and a report section each); rank the sheet "
        "with `squeal-delay propensity` and give the pipeline its leading modes"
    )

try:  # the coupled models, every model file read and checked before any job
    COUPLED_MODELS = {m.name: m for m in read_model_sheet(SPECS.coupled.sheet)}
except ModelSheetError as err:
    raise WorkflowError(f"Invalid configuration: coupled.sheet: {err}") from None


def library_digest():
    """Content hash of the library's sources, which every job's :func:`specs` carries."""
    digest = hashlib.sha256()
    source = Path(workflow.basedir, "src", "squeal_delay")
    for path in sorted([*source.rglob("*.py"), *source.rglob("*.yaml")]):
        digest.update(path.relative_to(workflow.basedir).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


LIBRARY = library_digest()

try:  # a bad measured signal stops the run before any job (a file already checked is not read again)
    SIGNAL_SAMPLES, SIGNAL_RATE_HZ = SPECS.timefreq.signal.checked_size(
        min_duration_s=2 * SPECS.timefreq.metrics_window_s,
        cache=Path(".snakemake", "squeal-delay", "signal_check.json"),
        salt=LIBRARY,
    )
except SignalError as err:
    raise WorkflowError(f"Invalid configuration: timefreq.signal.path: {err}") from None
try:  # and so does a spectrogram of it that would not fit in memory
    check_spectrogram_size(
        SIGNAL_SAMPLES,
        SIGNAL_RATE_HZ,
        SPECS.timefreq.window_s,
        SPECS.timefreq.hop_s,
    )
except InputError as err:
    raise WorkflowError(
        f"Invalid configuration: timefreq.hop_s: for {SPECS.timefreq.signal.path}: {err}"
    ) from None


def remove_damaged_outputs(root="results"):
    """A damaged output (a copy cut short, a truncation) is removed so its rule rebuilds it; Snakemake would
    otherwise trust it by its date. Only in the main process of a real run, and not while another run holds the
    lock (its files are being written); a dry run names them."""
    if not workflow.is_main_process or any(Path(".snakemake/locks").glob("*")):
        return
    for path, problem in damaged_files(root):
        if workflow.output_settings.dryrun:
            logger.warning(
                f"{path} is damaged ({problem}): a run will remove and rebuild it"
            )
        elif path.is_dir() and any(path.iterdir()):
            raise WorkflowError(
                f"{path} is a folder, with files in it, where the pipeline writes a file: move it away (nothing "
                "is deleted for you)"
            )
        else:
            logger.warning(
                f"{path} is damaged ({problem}): removed, so that its rule rebuilds it"
            )
            path.rmdir() if path.is_dir() else path.unlink()


remove_damaged_outputs()


def refuse_unwritable_folders(root="results"):
    """A folder of results/ that cannot be written (read-only, immutable, a full quota) stops the run before any
    job, named with the reason: a job there failed with a traceback, and Snakemake's clean-up with another.
    """
    if not workflow.is_main_process:
        return
    for folder, reason in unwritable_folders(root):
        raise WorkflowError(
            f"cannot write in {folder} ({reason}): the pipeline writes its outputs there; make it writable "
            "(chmod u+w, chattr -i) or build elsewhere"
        )


refuse_unwritable_folders()


STAND_IN_FOLDER = RESULTS.campaign("stand_in")
if (
    SPECS.campaign.sheet is None
):  # the bundled stand-in campaign, written by rule campaign_stand_in
    RECORDINGS = stand_in_recordings(STAND_IN_FOLDER)
else:
    try:
        RECORDINGS = {
            r.name: r
            for r in read_recording_sheet(
                SPECS.campaign.sheet, mode_names=MODE_SHEET.names
            )
        }
    except RecordingSheetError as err:
        raise WorkflowError(f"Invalid configuration: campaign.sheet: {err}") from None
    for _r in RECORDINGS.values():
        _problem = input_file_problem(_r.path)
        if _problem is not None:
            raise WorkflowError(
                f"Invalid configuration: campaign.sheet: {SPECS.campaign.sheet}: recording "
                f"{_r.name!r}: {_r.path}: {_problem}"
            )
        try:  # its ending, and what its header says, before any job reads it
            probe_recording(_r.path, _r.channel)
            # and of a sound-pressure record its trigger, its conditions, its calibration
            if _r.quantity == "sound_pressure":
                open_noise_record(_r)
        except (SignalError, RecordingSheetError) as err:
            raise WorkflowError(
                f"Invalid configuration: campaign.sheet: {SPECS.campaign.sheet}: recording "
                f"{_r.name!r}: {err}"
            ) from None


# acceleration records: their squeal events (Sec. 5); sound pressure: their brake applications (SAE J2521)
EVENT_RECORDINGS = [n for n, r in RECORDINGS.items() if r.quantity == "acceleration"]
NOISE_RECORDINGS = [n for n, r in RECORDINGS.items() if r.quantity == "sound_pressure"]


def specs(*names, **extra):
    """A job's parameters: the named specs (attributes of SPECS), the ``extra`` ones, and the library's digest.

    Every rule's ``params.specs`` is one of these. Snakemake reruns a job when the repr of its params changes; the
    specs' reprs list every field, and ``library`` (:func:`library_digest`) reruns every job when the library's
    sources change (Snakemake tracks a rule's own script, not the modules it imports).
    """
    return {name: getattr(SPECS, name) for name in names} | extra | {"library": LIBRARY}


SWEEPS = list(SPECS.sweeps)
MODES = list(MODE_SHEET.names)
MODELS = list(COUPLED_MODELS)


# the models with time runs (a run_delay_s in the sheet), and the contacts' runs of those whose files name contacts
RUN_MODELS = [name for name, m in COUPLED_MODELS.items() if m.run_delay_s is not None]
for _name in RUN_MODELS:
    _m, _runs = COUPLED_MODELS[_name], SPECS.coupled.runs
    try:
        check_run_step(_m.file.model, _m.run_delay_s, _runs.dt_s, _runs.scheme)
    except InputError as err:
        raise WorkflowError(
            f"Invalid configuration: coupled.runs.dt_s = {_runs.dt_s:g} for model {_name!r} of "
            f"{SPECS.coupled.sheet} (run_delay_s {_m.run_delay_s:g}): {err}"
        ) from None


# the models with coupled maps: those whose files name contacts (and the friction parts a map varies)
MAP_MODELS = [
    n
    for n, m in COUPLED_MODELS.items()
    if m.file.contacts and m.file.friction is not None
]
for _name in MAP_MODELS:
    _m, _maps = COUPLED_MODELS[_name], SPECS.coupled.maps
    try:
        check_run_step(
            _m.file.friction.at(_m.friction_to),
            _m.tau_max_s / _maps.delay_points,
            _maps.dt_s,
        )
        check_run_step(
            _m.file.friction.at(_m.friction_from),
            _m.tau_max_s / _maps.delay_points,
            _maps.dt_s,
        )
    except InputError as err:
        raise WorkflowError(
            f"Invalid configuration: coupled.maps for model {_name!r} of {SPECS.coupled.sheet} "
            f"(its smallest delay {_m.tau_max_s / _maps.delay_points:g} s): {err}"
        ) from None


# the models with limit cycles: the same as those with maps (contacts, and friction to continue in); the orbit
# solver takes delays of at most 12 periods of the fastest root a model may have
ORBIT_MODELS = list(MAP_MODELS)
for _name in ORBIT_MODELS:
    _m = COUPLED_MODELS[_name]
    try:
        check_orbit_delay(_m.file.model, _m.tau_max_s, parameter="tau_max_s")
    except InputError as err:
        raise WorkflowError(
            f"Invalid configuration: model {_name!r} of {SPECS.coupled.sheet}: its tau_max_s is too long for "
            f"its orbits: {err}"
        ) from None


def run_files(model):
    """The runs of a model with a run delay: linear, and with contact separation where its file names contacts."""
    kinds = ["linear"] + (["contact"] if COUPLED_MODELS[model].file.contacts else [])
    return [RESULTS.coupled(f"{model}/run_{kind}.parquet") for kind in kinds]


def model_file(wildcards):
    """The sheet and the model file of the model ``wildcards.model`` (its matrix files are in its params' digest)."""
    return [SPECS.coupled.sheet, COUPLED_MODELS[wildcards.model].file.path]


def linear_runs(names):
    """Paths of the linear runs named ``names`` (run names of SPECS.simulation.linear.runs)."""
    return [RESULTS.linear_run(name) for name in names]


def figures(*names):
    """Paths of the named figures' SVG (the report inlines them), by name."""
    return {name: RESULTS.figure(name)["svg"] for name in names}


ORBIT_BRANCHES = ["delay", "coupling"]
# every record() a rule declares; rule all asks for each, so that a table built before it had one gets it
RECORDS = {}


def record(csv, **wildcards):
    """The companion of a CSV output, ``<name>.csv.json``: the values its job was made with, which the job writes
    (squeal_delay.pipeline.jobs) and squeal_delay.io.read_metadata reads back. ``wildcards`` gives the values of a
    wildcard that takes fewer than all of its values here (``recording=NOISE_RECORDINGS``).
    """
    path = str(companion_json(csv))
    RECORDS[path] = wildcards
    return path


def all_records():
    """Every declared record, its wildcards expanded (rule all's input)."""
    values = {
        "parameter": SWEEPS,
        "mode": MODES,
        "model": MODELS,
        "recording": list(RECORDINGS),
        "branch": ORBIT_BRANCHES,
    }
    out = []
    for pattern, given in RECORDS.items():
        names = re.findall(r"{(\w+)}", pattern)
        out += expand(pattern, **({name: values[name] for name in names} | given))
    return out


def figure_outputs(name):
    """A figure rule's outputs: the ``png`` (in ``snakemake --report``, with its caption) and the ``svg`` (which
    report.html inlines, with the same caption)."""
    paths = RESULTS.figure(name)
    return {"png": reported(paths["png"], name), "svg": paths["svg"]}


def notebook_parameters(wildcards, input):
    """The notebook's inputs by name (figures as a mapping by name), and the figures' captions, for papermill."""
    out = {}
    for name, value in input.items():
        if name == "notebook":
            continue
        out[name] = {Path(f).stem: f for f in value} if name == "figures" else value
    out["captions"] = {name: CAPTIONS[name] for name in out.get("figures", {})}
    return out


# Snakemake's own report (snakemake --report): the key outputs by paper section, each with its caption
# (workflow/report/<name>.rst, which report.html shows too) and its provenance.
REPORT_SECTIONS = {
    "SCORECARD": "0. The reproduction scorecard",
    "STABILITY": "1. Stability (Sec. 2.2, 3.1)",
    "SENSITIVITY": "2. Sensitivity (Sec. 3.2-3.4)",
    "MODES": "3. A brake's modes (beyond the paper)",
    "SIMULATION": "4. Simulation (Sec. 4.1, 4.2.1)",
    "DISAPPEARANCE": "5. Disappearance (Sec. 4.2.2)",
    "TIMEFREQ": "6. Time-frequency (Sec. 5)",
    "CAMPAIGN": "7. A test campaign (Sec. 5, many recordings)",
    "MAPS": "8. Propensity maps (beyond the paper)",
    "ORBITS": "9. Limit cycles as periodic orbits (beyond the paper)",
    "COUPLED": "10. Coupled modes (beyond the paper)",
}
REPORT_ITEMS = {
    "fig_unstable_count": "STABILITY",
    "table1_stability": "STABILITY",
    "fig07": "SENSITIVITY",
    "fig08": "SENSITIVITY",
    "fig09": "SENSITIVITY",
    "fig10": "SENSITIVITY",
    "fig14": "SENSITIVITY",
    "chart_tau_coupling": "SENSITIVITY",
    "chart_tau_frequency": "SENSITIVITY",
    "propensity": "MODES",
    "mode_chart": "MODES",
    "fig12": "SIMULATION",
    "fig13": "SIMULATION",
    "fig16": "SIMULATION",
    "fig17": "SIMULATION",
    "fig19": "DISAPPEARANCE",
    "fig20": "DISAPPEARANCE",
    "fig_delay_rising": "DISAPPEARANCE",
    "fig21": "TIMEFREQ",
    "fig22": "TIMEFREQ",
    "fig23": "TIMEFREQ",
    "tf_comparison": "TIMEFREQ",
    "fig_campaign": "CAMPAIGN",
    "fig_campaign_drops": "CAMPAIGN",
    "fig_noise_matrix": "CAMPAIGN",
    "fig_occurrence": "CAMPAIGN",
    "map_amplitude": "MAPS",
    "map_frequency": "MAPS",
    "fig_orbit_delay": "ORBITS",
    "fig_orbit_coupling": "ORBITS",
    "fig_map_orbits": "ORBITS",
    "orbit_band_edges": "ORBITS",
    "scorecard": "SCORECARD",
    "coupled_table": "COUPLED",
    "coupled_cea": "COUPLED",
    "coupled_chart": "COUPLED",
    "coupled_onset": "COUPLED",
    "coupled_runs": "COUPLED",
    "coupled_map": "COUPLED",
    "coupled_orbit_branch": "COUPLED",
}


try:  # the captions of both reports, from one source (squeal_delay.pipeline.captions)
    CAPTIONS = read_captions(
        Path(workflow.basedir, "workflow", "report"), REPORT_ITEMS, config
    )
except ValueError as err:
    raise WorkflowError(f"Invalid caption: {err}") from None


def reported(path, name):
    """``path`` marked for Snakemake's report, with the caption workflow/report/<name>.rst and its section."""
    subcategory = next((w for w in ("{mode}", "{model}") if w in path), None)
    return report(
        path,
        caption=f"../report/{name}.rst",
        category=REPORT_SECTIONS[REPORT_ITEMS[name]],
        subcategory=subcategory,
    )
