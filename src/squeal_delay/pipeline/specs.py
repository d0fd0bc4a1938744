"""The one typed boundary between the pipeline's configuration and the library.

:func:`validate_config` takes a configuration as Snakemake (or a YAML file) gives it, coerces its values by the
schema's types (``snakemake --config`` hands every value over as text, and YAML 1.1 reads ``3e7`` as text),
fills the defaults, validates it against ``schemas/config.schema.yaml`` and checks the constraints between keys.
:func:`build_specs` then turns it, exactly once, into frozen typed specs: the mode, the simulation settings and
scenarios, the sweeps, charts, map, time-frequency settings and mode sheet. Rules, rule scripts and the command
line take these specs; nothing else unpacks the configuration.

The schema is the only source of defaults (:func:`schema_default` reads one); the library's dataclasses take
none for configured quantities. A wrong value raises :class:`ConfigError`, naming the key and what is allowed.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import yaml

from squeal_delay.errors import ConfigError
from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters
from squeal_delay.schemas import load_schema

if TYPE_CHECKING:  # jsonschema loads when a config is validated: a job that only unpickles its specs skips it
    import jsonschema

if TYPE_CHECKING:  # the science modules are imported when specs are built, so that reading a default is quick
    from squeal_delay.simulation.maps import MapSpec
    from squeal_delay.simulation.simulate import ContactSeparation, DelaySchedule, Excitation
    from squeal_delay.stability.sensitivity import SweepSpec

__all__ = [
    "schema_default",
    "default_config",
    "coerce",
    "validate_config",
    "StabilitySpec",
    "OnsetSpec",
    "ChartSpec",
    "LinearRunsSpec",
    "ContactRunSpec",
    "PreloadSpec",
    "SimulationRun",
    "SimulationSpec",
    "RampScenario",
    "DisappearanceSpec",
    "SignalSpec",
    "TimeFreqSpec",
    "MapJobsSpec",
    "ModeSheetSpec",
    "PipelineSpecs",
    "build_specs",
    "load_specs",
    "default_specs",
    "CHARTS",
]

#: Stability charts: plane name -> swept parameter (the rows).
CHARTS = {"tau_coupling": "coupling", "tau_frequency": "natural_frequency"}


def _resolve(schema: dict, root: dict) -> dict:
    ref = schema.get("$ref")
    if ref is None:
        return schema
    node = root
    for part in ref.removeprefix("#/").split("/"):
        node = node[part]
    return {**node, **{k: v for k, v in schema.items() if k != "$ref"}}


def _types(schema: dict) -> set[str]:
    t = schema.get("type", [])
    return {t} if isinstance(t, str) else set(t)


_NULLS = {"null", "Null", "NULL", "~"}
_TRUE = {"true", "True", "TRUE", "yes", "on"}
_FALSE = {"false", "False", "FALSE", "no", "off"}


def _from_text(text: str, schema: dict, root: dict):
    """A text value as the type the schema asks for, or the text itself if it cannot be read so."""
    types = _types(schema)
    stripped = text.strip()
    if "null" in types and stripped in _NULLS:
        return None
    if "integer" in types:
        try:
            return int(stripped)
        except ValueError:
            try:
                value = float(stripped)
            except ValueError:
                value = None
            if value is not None and math.isfinite(value) and value == int(value):
                return int(value)
    if "number" in types:
        try:
            return float(stripped)
        except ValueError:
            pass
    if "boolean" in types:
        if stripped in _TRUE:
            return True
        if stripped in _FALSE:
            return False
    if types & {"object", "array"} and stripped[:1] in ("{", "["):
        try:
            parsed = yaml.safe_load(stripped)
        except yaml.YAMLError:
            return text
        return coerce(parsed, schema, root)
    return text


def coerce(value, schema: dict | None = None, root: dict | None = None):
    """``value`` with text converted to the types ``schema`` gives (numbers, integers, booleans, null, and
    objects or lists written as YAML text), recursively; other values are returned as they are."""
    if schema is None:
        schema = root = load_schema()
    root = schema if root is None else root
    schema = _resolve(schema, root)
    if isinstance(value, str):
        return _from_text(value, schema, root)
    if isinstance(value, float) and "integer" in _types(schema) and math.isfinite(value) and value.is_integer():
        return int(value)  # 4.0 for a count is 4 (JSON schema calls it an integer; range() would not)
    if isinstance(value, dict) and "properties" in schema:
        props = schema["properties"]
        return {k: coerce(v, props[k], root) if k in props else v for k, v in value.items()}
    if isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [coerce(v, schema["items"], root) for v in value]
    return value


def _with_defaults(validator_class):
    """A validator class that fills in each property's default before validating it."""
    import jsonschema

    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():  # defaults stand beside a $ref, not behind it
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


@cache
def _validator_class():
    import jsonschema

    return _with_defaults(jsonschema.Draft202012Validator)


def _error_message(error: jsonschema.ValidationError) -> ConfigError:
    path = ".".join(str(p) for p in error.absolute_path)
    if error.validator == "additionalProperties":
        known = list(error.schema.get("properties", {}))
        unknown = sorted(set(error.instance) - set(known))
        where = f" under '{path}'" if path else ""
        return ConfigError(
            "",
            f"unknown config key(s) {', '.join(repr(u) for u in unknown)}{where}; allowed keys: {', '.join(known)}",
        )
    allowed = error.schema.get("description", "")
    text = f" = {error.instance!r}: {error.message}"
    if allowed:
        text += f". Allowed: {allowed}"
    return ConfigError(path or "(top level)", text)


def _validate(instance, schema: dict) -> None:
    errors = sorted(_validator_class()(schema).iter_errors(instance), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise _error_message(errors[0])


@cache
def _defaults() -> dict:
    config: dict = {}
    _validate(config, load_schema())
    return config


def default_config() -> dict:
    """The configuration with every key at its schema default (a fresh copy)."""
    return copy.deepcopy(_defaults())


def schema_default(dotted_key: str):
    """The schema's default for ``dotted_key`` (e.g. ``"simulation.contact.friction_coefficient"``)."""
    node = _defaults()
    for part in dotted_key.split("."):
        node = node[part]
    return copy.deepcopy(node)


def _check(condition: bool, key: str, message: str) -> None:
    if not condition:
        raise ConfigError(key, message)


def _cross_checks(c: dict) -> None:
    """Constraints across keys, which the schema cannot state."""
    for name, sweep in c["sweeps"].items():
        _check(sweep["start"] < sweep["stop"], f"sweeps.{name}", "start must be < stop")
        if sweep["spacing"] == "log":
            _check(sweep["start"] > 0, f"sweeps.{name}", "log spacing needs start > 0")
    onset = c["onset_vs_delay"]
    _check(onset["start_s"] < onset["stop_s"], "onset_vs_delay", "start_s must be < stop_s")
    sim = c["simulation"]
    dt = sim["dt_s"]
    lin = sim["linear"]
    for key in ("unstable_delays_s", "stable_delays_s"):
        for d in lin[key]:
            _check(d >= dt * (1 - 1e-12), f"simulation.linear.{key}", f"every delay must be >= dt_s ({dt:g} s)")
    table = lin["table_delays_s"]
    _check(table["start"] <= table["stop"], "simulation.linear.table_delays_s", "start must be <= stop")
    _check(table["start"] >= dt * (1 - 1e-12), "simulation.linear.table_delays_s", f"start must be >= dt_s ({dt:g})")
    _check(sim["contact"]["delay_s"] >= dt * (1 - 1e-12), "simulation.contact.delay_s", f"must be >= dt_s ({dt:g})")
    for key, duration in (("duration_s", lin["duration_s"]), ("table_duration_s", lin["table_duration_s"])):
        _check(
            2 * lin["fit_window_s"] <= duration,
            "simulation.linear.fit_window_s",
            f"two fit windows ({2 * lin['fit_window_s']:g} s) must fit in simulation.linear.{key} ({duration:g} s)",
        )
    e = sim["excitation"]
    _check(e["width_s"] >= dt, "simulation.excitation.width_s", f"must be at least one step dt_s ({dt:g} s)")
    for key, duration in (
        ("linear.duration_s", lin["duration_s"]),
        ("contact.duration_s", sim["contact"]["duration_s"]),
    ):
        _check(
            e["start_s"] + e["width_s"] < duration,
            "simulation.excitation.start_s",
            f"the pulse must end before simulation.{key} ({duration:g} s)",
        )
    pre = sim["preload"]
    _check(pre["start_N"] < pre["stop_N"], "simulation.preload", "start_N must be < stop_N")
    _check(pre["settle_s"] < pre["duration_s"], "simulation.preload", "settle_s must be < duration_s")
    d = c["disappearance"]
    lo, hi = d["bounded_window_s"]
    _check(lo < hi <= d["duration_s"], "disappearance.bounded_window_s", "need start < end <= duration_s")
    for key, r in (("disappearance", d), ("disappearance.rising", d["rising"])):
        for name in ("tau_initial_s", "tau_final_s"):
            _check(r[name] >= dt * (1 - 1e-12), f"{key}.{name}", f"must be >= simulation.dt_s ({dt:g} s)")
        _check(
            d["excitation_start_s"] < r["duration_s"], "disappearance.excitation_start_s", f"must be < {key}.duration_s"
        )
    for key, rows, cols in (
        ("charts", c["charts"]["parameter_points"], c["charts"]["tau_points"]),
        ("modes", c["modes"]["chart_coupling_points"], c["modes"]["chart_tau_points"]),
        ("maps", c["maps"]["points"], c["maps"]["tau_points"]),
    ):
        _check(
            rows * cols <= MAX_GRID_CELLS,
            key,
            f"a grid of {rows} x {cols} = {rows * cols:g} cells is more than {MAX_GRID_CELLS:g} (each cell needs "
            "some 100 bytes while it is computed)",
        )
    from squeal_delay.simulation.simulate import check_run_size

    # every stored run must fit in memory (before the spectrogram of a run, whose size follows from it)
    for key, duration, arrays in (
        ("simulation.linear.duration_s", lin["duration_s"], 4),
        ("simulation.linear.table_duration_s", lin["table_duration_s"], 4),
        ("simulation.contact.duration_s", sim["contact"]["duration_s"], 4),
        ("simulation.preload.duration_s", pre["duration_s"], pre["points"]),
        ("disappearance.duration_s", d["duration_s"], 4),
        ("disappearance.rising.duration_s", d["rising"]["duration_s"], 4),
    ):
        try:
            check_run_size(dt, duration, arrays)
        except ValueError as err:
            raise ConfigError(f"{key} (with simulation.dt_s = {dt:g} s)", str(err)) from None
    from squeal_delay.signals.timefreq import (
        check_spectrogram_size,  # scipy.signal: imported only when a config is checked
    )

    tf = c["timefreq"]
    _check(tf["hop_s"] <= tf["window_s"], "timefreq.hop_s", "must be <= timefreq.window_s")
    for key, duration in (("disappearance.duration_s", d["duration_s"]),):
        try:
            check_spectrogram_size(round(duration / dt), 1.0 / dt, tf["window_s"], tf["hop_s"])
        except ValueError as err:
            raise ConfigError("timefreq.hop_s", f"for the simulated run ({key}): {err}") from None
    m = c["maps"]
    _check(
        m["shards"] <= m["points"] * m["tau_points"],
        "maps.shards",
        f"{m['shards']} shards for a map of {m['points'] * m['tau_points']} cells: at most one shard a cell",
    )
    _check(m["start"] < m["stop"], "maps", "start must be < stop")
    _check(m["tau_min_s"] < m["tau_max_s"], "maps", "tau_min_s must be < tau_max_s")
    _check(m["tau_min_s"] >= dt * (1 - 1e-12), "maps.tau_min_s", f"must be >= simulation.dt_s ({dt:g} s)")
    _check(m["min_duration_s"] <= m["max_duration_s"], "maps", "min_duration_s must be <= max_duration_s")
    o = c["orbits"]
    _check(o["delay_from_s"] < o["delay_to_s"], "orbits", "delay_from_s must be < delay_to_s")
    _check(o["coupling_from"] < o["coupling_to"], "orbits", "coupling_from must be < coupling_to")
    _check(
        o["check_duration_s"] / o["check_dt_s"] <= 2e8,
        "orbits.check_duration_s",
        f"{o['check_duration_s'] / o['check_dt_s']:.3g} steps of orbits.check_dt_s per check run; at most 2e8",
    )


def _check_finite(value, where: str) -> None:
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(where, f"{value!r}: must be a finite number")
    if isinstance(value, dict):
        for k, v in value.items():
            _check_finite(v, f"{where}.{k}" if where else str(k))
    elif isinstance(value, list):
        for v in value:
            _check_finite(v, where)


#: The most cells of a stability chart or a propensity map (4e6: 2000 x 2000).
MAX_GRID_CELLS = 4_000_000

#: The most characters of text (keys and strings, aliases expanded) a configuration may hold; the default has
#: about 1400.
MAX_CONFIG_TEXT = 100_000

#: The most values (keys, list items and scalars, aliases expanded) a configuration may hold. The default has
#: about 200; a YAML "billion laughs" of nested aliases expands to millions and would hang every walk over it.
MAX_CONFIG_VALUES = 20_000


def _check_size(config) -> None:
    """Count the values of ``config`` as expanded, stopping as soon as the count passes the limit."""
    count = text = 0
    stack = [config]
    while stack:
        node = stack.pop()
        count += 1
        if isinstance(node, str):
            text += len(node)
            if text > MAX_CONFIG_TEXT:
                raise ConfigError(
                    "",
                    f"the configuration holds more than {MAX_CONFIG_TEXT} characters of text once YAML aliases are "
                    "expanded (the default holds about 1400): refused as absurd",
                )
        if count > MAX_CONFIG_VALUES:
            raise ConfigError(
                "",
                f"the configuration holds more than {MAX_CONFIG_VALUES} values once YAML aliases are expanded "
                "(the default holds about 200): refused as absurd",
            )
        if isinstance(node, dict):
            stack.extend(node.values())
            stack.extend(k for k in node if isinstance(k, str))
        elif isinstance(node, list):
            stack.extend(node)


def validate_config(config: dict) -> dict:
    """The configuration coerced to the schema's types, completed with its defaults, validated and cross-checked.

    Returns a new dict; raises :class:`ConfigError` naming the first wrong key and what is allowed.
    """
    _check_size(config)
    schema = load_schema()
    checked = coerce(copy.deepcopy(dict(config)), schema)
    _check_finite(checked, "")
    _validate(checked, schema)
    _cross_checks(checked)
    return checked


# --- the specs -------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StabilitySpec:
    """The direct method's delay range (Sec. 2.2, Table 1) and the spectral scan's size."""

    tau_max_s: float
    scan_points: int


@dataclass(frozen=True)
class OnsetSpec:
    """Fig. 14: the rightmost root followed over ``points`` delays from ``start_s`` to ``stop_s``."""

    start_s: float
    stop_s: float
    points: int


@dataclass(frozen=True)
class ChartSpec:
    """An exact stability chart: delays 0..tau_max_s against the values of ``axis`` (the swept parameter)."""

    plane: str
    axis: SweepSpec
    tau_max_s: float
    tau_points: int
    marked_delays_s: tuple[float, ...]


@dataclass(frozen=True)
class LinearRunsSpec:
    """The linear runs of Figs 12, 13 and the frequency table of Sec. 4.1."""

    duration_s: float
    unstable_delays_s: tuple[float, ...]
    stable_delays_s: tuple[float, ...]
    table_delays_s: tuple[float, ...]
    table_duration_s: float
    fit_window_s: float

    @property
    def unstable_runs(self) -> tuple[str, ...]:
        """The run names of ``unstable_delays_s`` (Fig. 12): ``unstable_1``, ``unstable_2``, ..."""
        return tuple(f"unstable_{i}" for i in range(1, len(self.unstable_delays_s) + 1))

    @property
    def stable_runs(self) -> tuple[str, ...]:
        """The run names of ``stable_delays_s`` (Fig. 13): ``stable_1``, ``stable_2``, ..."""
        return tuple(f"stable_{i}" for i in range(1, len(self.stable_delays_s) + 1))

    @property
    def runs(self) -> dict[str, float]:
        """Every linear run's delay (s) by its run name, the unstable runs first. The name, not the delay, makes
        the file name, so the delay reaches its run with all its digits."""
        names = self.unstable_runs + self.stable_runs
        return dict(zip(names, self.unstable_delays_s + self.stable_delays_s, strict=True))


@dataclass(frozen=True)
class ContactRunSpec:
    """The contact-separation run of Fig. 16."""

    delay_s: float
    contact: ContactSeparation
    duration_s: float


@dataclass(frozen=True)
class PreloadSpec:
    """Fig. 17: the amplitude over the preloads ``normal_forces_N``."""

    normal_forces_N: tuple[float, ...]
    duration_s: float
    settle_s: float


@dataclass(frozen=True)
class SimulationRun:
    """One stored run of Figs 12, 13 or 16: its run name (the file's name) and the values it is made with."""

    name: str
    delay_s: float
    duration_s: float
    contact: ContactSeparation | None


@dataclass(frozen=True)
class SimulationSpec:
    """Sec. 4.1, 4.2.1: the step, the history interpolation, the excitation and the runs."""

    dt_s: float
    history: str
    excitation: Excitation
    linear: LinearRunsSpec
    contact: ContactRunSpec
    preload: PreloadSpec

    def linear_run(self, name: str) -> SimulationRun:
        """The linear run named ``name`` (one of :attr:`LinearRunsSpec.runs`)."""
        return SimulationRun(name, self.linear.runs[name], self.linear.duration_s, None)

    @property
    def contact_run(self) -> SimulationRun:
        """The contact-separation run of Fig. 16."""
        return SimulationRun("contact", self.contact.delay_s, self.contact.duration_s, self.contact.contact)


@dataclass(frozen=True)
class RampScenario:
    """A run whose delay is held, then ramped (Sec. 4.2.2, Fig. 19), with contact separation."""

    schedule: DelaySchedule
    tau_initial_s: float
    ramp_rate_s_per_s: float
    excitation: Excitation
    duration_s: float

    @property
    def ramp_start_s(self) -> float:
        return self.schedule.times_s[1]

    def crossing_time_s(self, delay_s: float) -> float:
        """When the ramp passes ``delay_s`` (s), extrapolating the ramp if it does not reach it."""
        return self.ramp_start_s + (delay_s - self.tau_initial_s) / self.ramp_rate_s_per_s


@dataclass(frozen=True)
class DisappearanceSpec:
    """Sec. 4.2.2: the falling delay (Figs 19, 20), the reverse case, and how the fade is timed."""

    falling: RampScenario
    rising: RampScenario
    bounded_window_s: tuple[float, float]
    fade_thresholds_rel: tuple[float, ...]


@dataclass(frozen=True)
class SignalSpec:
    """The measured signal compared with the simulation (Sec. 5, Fig. 21)."""

    path: str
    column: str | None
    sampling_rate_hz: float | None
    label: str
    time_unit: str | None = None

    def read(self, min_duration_s: float = 0.0):
        """The signal, read and checked (:func:`squeal_delay.signals.measured.read_signal`)."""
        from squeal_delay.signals.measured import read_signal

        return read_signal(
            self.path, self.sampling_rate_hz, self.column, min_duration_s=min_duration_s, time_unit=self.time_unit
        )

    def checked_size(self, min_duration_s: float = 0.0, cache=None, salt: str = "") -> tuple[int, float]:
        """(samples, sampling rate in Hz) of the signal after :meth:`read`'s checks, which raise as there.

        With ``cache`` (a JSON file) a file already checked is not read again while its size, modification
        time and inode, these settings and ``salt`` (the library's content hash) are unchanged; the Snakefile
        uses it so that a dry run does not parse the recording each time."""
        import hashlib
        import json

        from squeal_delay.io import write_json

        key = None
        if cache is not None:
            try:
                st = Path(self.path).stat()
                ident = [str(Path(self.path).resolve()), st.st_size, st.st_mtime_ns, st.st_ino]
            except OSError:
                ident = None
            if ident is not None:
                settings = [ident, self.column, self.sampling_rate_hz, self.time_unit, min_duration_s, salt]
                key = hashlib.sha256(json.dumps(settings, default=repr).encode()).hexdigest()[:24]
                try:
                    known = json.loads(Path(cache).read_text())
                except (OSError, ValueError):
                    known = {}
                if isinstance(known, dict) and isinstance(known.get(key), list) and len(known[key]) == 2:
                    return int(known[key][0]), float(known[key][1])
        signal = self.read(min_duration_s)
        size = (len(signal.values), float(signal.sampling_rate_hz))
        if key is not None:
            try:
                Path(cache).parent.mkdir(parents=True, exist_ok=True)
                write_json(cache, {key: list(size)})  # the latest check only: the file stays small
            except OSError:
                pass  # a cache that cannot be written only costs the next call a read
        return size


@dataclass(frozen=True)
class TimeFreqSpec:
    """Sec. 5, Figs 21-23: spectrogram settings and the measured signal."""

    window_s: float
    hop_s: float
    metrics_window_s: float
    detail_halfwidth_s: float
    signal: SignalSpec


@dataclass(frozen=True)
class MapJobsSpec:
    """A propensity map and how it is split into jobs."""

    map: MapSpec
    contact: ContactSeparation
    excitation: Excitation
    shards: int
    threads_per_shard: int
    mem_mb_per_shard: int
    runtime_min_per_shard: int


@dataclass(frozen=True)
class OrbitsSpec:
    """The branches of periodic orbits (squeal_delay.orbits.core): in tau over [delay_from_s, delay_to_s], in k_n over
    [coupling_from, coupling_to] at ``delay_s``, with ``contact``; ``points`` orbits per branch, and
    ``check_points`` long simulations (at most ``check_duration_s``, step ``check_dt_s``) per bounded band."""

    delay_from_s: float
    delay_to_s: float
    coupling_from: float
    coupling_to: float
    points: int
    check_points: int
    check_duration_s: float
    check_dt_s: float
    delay_s: float
    contact: ContactSeparation


@dataclass(frozen=True)
class ModeSheetSpec:
    """The mode sheet and how each of its modes is analysed."""

    path: str
    tau_max_periods: float
    chart_tau_points: int
    chart_coupling_points: int
    chart_coupling_factor: float


@dataclass(frozen=True)
class CampaignSpec:
    """A test campaign: the recording sheet (None: the bundled stand-in), the detection threshold (None:
    relative) and each recording job's resources."""

    sheet: str | None
    threshold: float | None
    threads_per_job: int
    mem_mb_per_job: int
    runtime_min_per_job: int


@dataclass(frozen=True)
class PipelineSpecs:
    """Everything the pipeline is configured to do, typed; ``config`` is the validated configuration."""

    mode: ModeParameters
    stability: StabilitySpec
    sweeps: dict
    onset: OnsetSpec
    charts: dict
    simulation: SimulationSpec
    disappearance: DisappearanceSpec
    timefreq: TimeFreqSpec
    maps: MapJobsSpec
    orbits: OrbitsSpec
    mode_sheet: ModeSheetSpec
    campaign: CampaignSpec
    paper_table1: str
    paper_rekasius_pairs: str
    report_title: str
    config: dict

    @property
    def is_paper_mode(self) -> bool:
        """Whether the configured mode is the paper's example mode of Sec. 3.1."""
        return self.mode == PAPER_MODE


def _build(key: str, factory, *args, **kwargs):
    """Call a constructor, turning its ValueError into a ConfigError naming ``key``."""
    try:
        return factory(*args, **kwargs)
    except ValueError as err:
        raise ConfigError(key, str(err)) from None


def _ramp(key: str, r: dict, excitation: Excitation, start_s: float) -> RampScenario:
    from squeal_delay.simulation.simulate import DelaySchedule, Excitation

    schedule = _build(
        key, DelaySchedule.ramp, r["tau_initial_s"], r["ramp_start_s"], r["ramp_rate_s_per_s"], r["tau_final_s"]
    )
    return RampScenario(
        schedule=schedule,
        tau_initial_s=r["tau_initial_s"],
        ramp_rate_s_per_s=r["ramp_rate_s_per_s"],
        excitation=_build(key, Excitation, excitation.amplitude_m_s2, start_s, excitation.width_s, excitation.shape),
        duration_s=r["duration_s"],
    )


def build_specs(config: dict) -> PipelineSpecs:
    """Validate ``config`` (see :func:`validate_config`) and turn it into :class:`PipelineSpecs`."""
    from squeal_delay.simulation.maps import MapSpec, map_axes
    from squeal_delay.simulation.simulate import ContactSeparation, Excitation, check_resolved
    from squeal_delay.stability.sensitivity import SweepSpec

    c = validate_config(config)
    mode = _build("mode", ModeParameters, **c["mode"])
    sweeps = {name: _build(f"sweeps.{name}", SweepSpec, parameter=name, **s) for name, s in c["sweeps"].items()}
    ch = c["charts"]
    charts = {
        plane: ChartSpec(
            plane=plane,
            axis=_build(
                f"sweeps.{parameter}",
                SweepSpec,
                parameter,
                c["sweeps"][parameter]["start"],
                c["sweeps"][parameter]["stop"],
                ch["parameter_points"],
                c["sweeps"][parameter]["spacing"],
            ),
            tau_max_s=ch["tau_max_s"],
            tau_points=ch["tau_points"],
            marked_delays_s=tuple(ch["marked_delays_s"]),
        )
        for plane, parameter in CHARTS.items()
    }
    s = c["simulation"]
    e = s["excitation"]
    excitation = _build("simulation.excitation", Excitation, e["amplitude_m_s2"], e["start_s"], e["width_s"], "rect")
    ct = s["contact"]
    contact = _build(
        "simulation.contact", ContactSeparation, ct["normal_force_N"], ct["friction_coefficient"], ct["modal_mass_kg"]
    )
    lin = s["linear"]
    table = lin["table_delays_s"]
    pre = s["preload"]
    simulation = SimulationSpec(
        dt_s=s["dt_s"],
        history=s["history"],
        excitation=excitation,
        linear=LinearRunsSpec(
            duration_s=lin["duration_s"],
            unstable_delays_s=tuple(lin["unstable_delays_s"]),
            stable_delays_s=tuple(lin["stable_delays_s"]),
            table_delays_s=tuple(float(v) for v in np.linspace(table["start"], table["stop"], table["points"])),
            table_duration_s=lin["table_duration_s"],
            fit_window_s=lin["fit_window_s"],
        ),
        contact=ContactRunSpec(delay_s=ct["delay_s"], contact=contact, duration_s=ct["duration_s"]),
        preload=PreloadSpec(
            normal_forces_N=tuple(float(v) for v in np.linspace(pre["start_N"], pre["stop_N"], pre["points"])),
            duration_s=pre["duration_s"],
            settle_s=pre["settle_s"],
        ),
    )
    d = c["disappearance"]
    disappearance = DisappearanceSpec(
        falling=_ramp("disappearance", d, excitation, d["excitation_start_s"]),
        rising=_ramp("disappearance.rising", d["rising"], excitation, d["excitation_start_s"]),
        bounded_window_s=tuple(d["bounded_window_s"]),
        fade_thresholds_rel=tuple(d["fade_thresholds_rel"]),
    )
    tf = c["timefreq"]
    sig = tf["signal"]
    timefreq = TimeFreqSpec(
        window_s=tf["window_s"],
        hop_s=tf["hop_s"],
        metrics_window_s=tf["metrics_window_s"],
        detail_halfwidth_s=tf["detail_halfwidth_s"],
        signal=SignalSpec(sig["path"], sig["column"], sig["sampling_rate_hz"], sig["label"], sig["time_unit"]),
    )
    m = c["maps"]
    map_keys = [k for k in MapSpec.__dataclass_fields__ if k != "dt_s"]
    maps = MapJobsSpec(
        map=_build("maps", MapSpec, **{k: m[k] for k in map_keys}, dt_s=s["dt_s"]),
        contact=contact,
        excitation=excitation,
        shards=m["shards"],
        threads_per_shard=m["threads_per_shard"],
        mem_mb_per_shard=m["mem_mb_per_shard"],
        runtime_min_per_shard=m["runtime_min_per_shard"],
    )
    # the step must resolve the configured mode, and every row of a coupling map
    _build("simulation.dt_s", check_resolved, ModeArrays.of(mode), s["dt_s"])
    if maps.map.parameter == "coupling":
        values, _ = map_axes(maps.map)
        rows = ModeArrays.of(mode).with_coupling(values)
        _build("maps.stop", check_resolved, rows, s["dt_s"])
    from squeal_delay.orbits.core import check_delay_periods

    # the orbit solver's reach (after the step's check: a mode the step cannot resolve is the first problem)
    for key, delay in (("orbits.delay_to_s", c["orbits"]["delay_to_s"]), ("simulation.contact.delay_s", ct["delay_s"])):
        _build(key, check_delay_periods, delay, mode.natural_frequency_hz)
    ms = c["modes"]
    mode_sheet = ModeSheetSpec(path=c["mode_sheet"], **ms)
    return PipelineSpecs(
        mode=mode,
        stability=StabilitySpec(**c["stability"]),
        sweeps=sweeps,
        onset=OnsetSpec(**c["onset_vs_delay"]),
        charts=charts,
        simulation=simulation,
        disappearance=disappearance,
        timefreq=timefreq,
        maps=maps,
        orbits=OrbitsSpec(**c["orbits"], delay_s=ct["delay_s"], contact=contact),
        mode_sheet=mode_sheet,
        campaign=CampaignSpec(**c["campaign"]),
        paper_table1=c["paper"]["table1"],
        paper_rekasius_pairs=c["paper"]["rekasius_pairs"],
        report_title=c["report"]["title"],
        config=c,
    )


def load_specs(*paths) -> PipelineSpecs:
    """Specs from YAML config files, later files overriding earlier ones key by key (as ``--configfile``)."""
    merged: dict = {}
    for path in paths:
        text = Path(path).read_text(encoding="utf-8")
        _merge(merged, yaml.safe_load(text) or {})
    return build_specs(merged)


def _merge(base: dict, update: dict) -> None:
    for k, v in update.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _merge(base[k], v)
        else:
            base[k] = v


def default_specs() -> PipelineSpecs:
    """The specs of the schema's defaults (the paper's set-up)."""
    return build_specs({})


# --- the config's reference (config/README.md) ----------------------------------------------------------------

#: The line after which config/README.md holds :func:`config_reference` (everything before it is written by hand).
CONFIG_REFERENCE_MARK = (
    "<!-- The reference below is generated from the schema: python -m squeal_delay.pipeline.specs config/README.md -->"
)


def _config_keys(schema: dict, root: dict, path: tuple = (), inherited=None):
    """(dotted key, its schema, its default or the default an enclosing object gives it) of every leaf key, in
    the schema's order ($refs resolved)."""
    node = _resolve(schema, root)
    default = inherited if inherited is not None else node.get("default")  # an enclosing default is filled first
    props = node.get("properties")
    if not props:
        yield ".".join(path), node, default
        return
    for name, sub in props.items():
        yield from _config_keys(sub, root, (*path, name), default.get(name) if isinstance(default, dict) else None)


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def config_reference() -> str:
    """Markdown tables of every config key: its type, default and what is allowed (from the schema's
    descriptions, the only source of the defaults), one table per top-level section."""
    root = load_schema("config")
    out = []
    section = None
    for key, node, default in _config_keys(root, root):
        top = key.split(".", 1)[0]
        if top != section:
            section = top
            described = _resolve(root["properties"][top], root).get("description", "")
            out += ["", f"### `{top}`", ""]
            if described:
                out += [_cell(described[:1].upper() + described[1:]) + ".", ""]
            out += ["| key | type | default | meaning and allowed values |", "|---|---|---|---|"]
        kind = "one of " + ", ".join(map(str, node["enum"])) if "enum" in node else " or ".join(sorted(_types(node)))
        shown = _config_value(default) if default is not None or "default" in node else "(required)"
        out.append(f"| `{key}` | {_cell(kind)} | {_cell(shown)} | {_cell(node.get('description', ''))} |")
    return "\n".join(out).lstrip("\n") + "\n"


def _config_value(value) -> str:
    """A default as the config file would spell it."""
    if value is None:
        return "`null`"
    if isinstance(value, bool):
        return f"`{str(value).lower()}`"
    if isinstance(value, float) and value != 0 and not (1e-3 <= abs(value) < 1e5):
        return f"`{value:.6g}`"
    if isinstance(value, list | dict):
        import json

        return f"`{json.dumps(value)}`"
    return f"`{value}`"


def write_config_reference(path) -> Path:
    """Replace the generated part of ``path`` (after :data:`CONFIG_REFERENCE_MARK`) by :func:`config_reference`."""
    from squeal_delay.io import write_text

    path = Path(path)
    text = path.read_text(encoding="utf-8")
    head = text.split(CONFIG_REFERENCE_MARK, 1)[0].rstrip("\n")
    return write_text(path, f"{head}\n\n{CONFIG_REFERENCE_MARK}\n\n{config_reference()}")


if __name__ == "__main__":  # python -m squeal_delay.pipeline.specs config/README.md
    import sys

    write_config_reference(sys.argv[1])
