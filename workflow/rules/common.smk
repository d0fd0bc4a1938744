# Helpers shared by the rules: config validation and the conda environment.

import hashlib
from pathlib import Path

import jsonschema
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

CONDA_ENV = "../../envs/squeal-delay.yaml"


def config_error_message(error):
    """A one-paragraph message naming the config key and what is allowed."""
    path = ".".join(str(p) for p in error.absolute_path)
    if error.validator == "additionalProperties":
        known = list(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        where = f" under '{path}'" if path else ""
        return (
            f"unknown config key(s) {', '.join(repr(u) for u in unknown)}{where}; "
            f"allowed keys: {', '.join(known)}"
        )
    allowed = error.schema.get("description", "")
    text = f"config key '{path or '(top level)'}' = {error.instance!r}: {error.message}"
    if allowed:
        text += f". Allowed: {allowed}"
    if isinstance(error.instance, str) and error.validator == "type":
        try:
            float(error.instance)
            text += " (YAML reads a number such as 3e7 as text; write 3.0e+7)"
        except ValueError:
            pass
    return text


def validate_config(config):
    """Validate against the schema (filling defaults) before any job starts."""
    try:
        validate(config, schema="../schemas/config.schema.yaml")
    except WorkflowError as err:
        cause = err.__context__
        if isinstance(cause, jsonschema.ValidationError):
            message = config_error_message(cause)
            raise WorkflowError(f"Invalid configuration: {message}") from None
        raise


def check_ranges(config):
    """Constraints across keys, which the schema cannot state: start < stop, log spacing above 0."""
    problems = []
    for name, spec in config["sweeps"].items():
        if not spec["start"] < spec["stop"]:
            problems.append(f"sweeps.{name}: start must be < stop")
        if spec.get("spacing") == "log" and not spec["start"] > 0:
            problems.append(f"sweeps.{name}: log spacing needs start > 0")
    onset = config["onset_vs_delay"]
    if not onset["start_s"] < onset["stop_s"]:
        problems.append("onset_vs_delay: start_s must be < stop_s")
    if problems:
        raise WorkflowError("Invalid configuration: " + "; ".join(problems))


validate_config(config)
check_ranges(config)


def mode_params():
    """The mode of Eq. (1) from the config, as keyword arguments of ModeParameters."""
    return dict(config["mode"])


SWEEPS = ["natural_frequency", "damping_ratio", "coupling"]
CHARTS = {"tau_coupling": "coupling", "tau_frequency": "natural_frequency"}


def sweep_spec(wildcards):
    """The config of the sweep named by the wildcard ``parameter``."""
    return dict(config["sweeps"][wildcards.parameter], parameter=wildcards.parameter)


def chart_spec(wildcards):
    """Axes of the chart named by the wildcard ``plane``: delays from `charts`, parameter from `sweeps`."""
    parameter = CHARTS[wildcards.plane]
    sweep = dict(config["sweeps"][parameter])
    sweep.update(points=config["charts"]["parameter_points"], parameter=parameter)
    charts = config["charts"]
    return {
        "sweep": sweep,
        "tau_max_s": charts["tau_max_s"],
        "tau_points": charts["tau_points"],
    }


def linear_runs(delays):
    """Paths of the linear runs at these delays (s)."""
    return [f"results/simulations/linear_tau{float(d):g}.parquet" for d in delays]


def contact_run():
    """Path of the contact-separation run of Fig 16."""
    c = config["simulation"]["contact"]
    return f"results/simulations/contact_tau{float(c['delay_s']):g}_N{float(c['normal_force_N']):g}.parquet"


def disappearance_scenario():
    """The falling-delay run of Sec. 4.2.2 (Figs 19, 20)."""
    d = config["disappearance"]
    keys = (
        "tau_initial_s",
        "ramp_start_s",
        "ramp_rate_s_per_s",
        "tau_final_s",
        "duration_s",
    )
    return dict(
        {k: d[k] for k in keys},
        excitation_start_s=d["excitation_start_s"],
        bounded_window_s=d["bounded_window_s"],
        fade_thresholds_rel=d["fade_thresholds_rel"],
    )


def rising_scenario():
    """The reverse case: the delay rises through the threshold."""
    d = config["disappearance"]
    return dict(d["rising"], excitation_start_s=d["excitation_start_s"])


def check_signal_file(config):
    """Read the configured measured signal now, so a bad file stops the run before any job."""
    try:
        from squeal_delay.signals import SignalError, read_signal
    except (
        ImportError
    ):  # e.g. --sdm conda without the package here: the rules check it instead
        return
    s = config["timefreq"]["signal"]
    try:
        read_signal(
            s["path"],
            s["sampling_rate_hz"],
            s["column"],
            min_duration_s=2 * config["timefreq"]["metrics_window_s"],
        )
    except SignalError as err:
        raise WorkflowError(
            f"Invalid configuration: timefreq.signal.path: {err}"
        ) from None


check_signal_file(config)


def library_digest():
    """Content hash of the library's sources. Every rule carries it as a parameter, so that editing the
    library reruns the rules (Snakemake tracks a rule's own script, not the modules it imports).
    """
    digest = hashlib.sha256()
    for path in sorted(Path(workflow.basedir, "src", "squeal_delay").rglob("*.py")):
        digest.update(path.relative_to(workflow.basedir).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


LIBRARY = library_digest()
