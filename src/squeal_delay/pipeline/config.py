"""The pipeline's configuration checked whole: coerced by the schema's types (``snakemake --config`` hands every value
over as text, and YAML 1.1 reads ``3e7`` as text), completed with the schema's defaults (the only source of
defaults), validated against ``schemas/config.schema.yaml``, and checked for the constraints between keys and the
sizes the machine can hold. A wrong value raises :class:`squeal_delay.errors.ConfigError`, naming the key and what
is allowed. Also the generated reference of every key (``config/README.md``).
"""

from __future__ import annotations

import copy
import math
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from squeal_delay.errors import ConfigError, InputError
from squeal_delay.model.mode import MIN_NATURAL_FREQUENCY_HZ
from squeal_delay.schemas import load_schema

if TYPE_CHECKING:  # jsonschema loads when a config is validated: a job that only unpickles its specs skips it
    import jsonschema
if TYPE_CHECKING:  # the science modules are imported when specs are built, so that reading a default is quick
    pass

__all__ = ["schema_default", "default_config", "coerce", "validate_config"]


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
    low = c["sweeps"]["natural_frequency"]["start"]
    _check(
        low >= MIN_NATURAL_FREQUENCY_HZ,
        "sweeps.natural_frequency.start",
        f"= {low!r}: natural frequencies start at {MIN_NATURAL_FREQUENCY_HZ:g} Hz (mode.natural_frequency_hz's floor)",
    )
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
    from squeal_delay.simulation.inputs import check_run_size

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
        except InputError as err:
            raise ConfigError(f"{key} (with simulation.dt_s = {dt:g} s)", str(err)) from None
    from squeal_delay.signals.timefreq import (
        check_spectrogram_size,  # scipy.signal: imported only when a config is checked
    )

    tf = c["timefreq"]
    _check(tf["hop_s"] <= tf["window_s"], "timefreq.hop_s", "must be <= timefreq.window_s")
    for key, duration in (("disappearance.duration_s", d["duration_s"]),):
        try:
            check_spectrogram_size(round(duration / dt), 1.0 / dt, tf["window_s"], tf["hop_s"])
        except InputError as err:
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


#: The line after which config/README.md holds :func:`config_reference` (everything before it is written by hand).
CONFIG_REFERENCE_MARK = (
    "<!-- The reference below is generated from the schema: python -m squeal_delay.pipeline.config config/README.md -->"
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


if __name__ == "__main__":  # python -m squeal_delay.pipeline.config config/README.md
    import sys

    write_config_reference(sys.argv[1])
