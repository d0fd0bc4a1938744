"""The typed boundary: coercion by the schema's types, defaults from the schema alone, errors naming the key."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import yaml

from squeal_delay.errors import ConfigError
from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.pipeline.config import coerce, default_config, schema_default, validate_config
from squeal_delay.pipeline.specs import build_specs, default_specs, load_specs
from squeal_delay.schemas import load_schema
from squeal_delay.simulation.inputs import ContactSeparation, DelaySchedule, Excitation
from squeal_delay.simulation.maps import MapSpec

ROOT = Path(__file__).resolve().parents[2]


def test_text_is_read_as_the_type_the_schema_gives():
    # what snakemake --config mode='{...}' hands over (YAML's BaseLoader: every scalar is text)
    given = {
        "mode": {"natural_frequency_hz": "1800.0", "damping_ratio": "0.01", "coupling_per_s2": "5.0e+7"},
        "stability": {"scan_points": "11", "tau_max_s": "3e-3"},
        "charts": {"marked_delays_s": ["0.0003", "0.00031"]},
        "timefreq": {"signal": {"sampling_rate_hz": "null", "column": "accel", "label": "42"}},
        "simulation": "{dt_s: 2.0e-5, linear: {stable_delays_s: [0.0004]}}",
    }
    out = coerce(given)
    assert out["mode"] == {"natural_frequency_hz": 1800.0, "damping_ratio": 0.01, "coupling_per_s2": 5e7}
    assert out["stability"] == {"scan_points": 11, "tau_max_s": 0.003}
    assert out["charts"]["marked_delays_s"] == [0.0003, 0.00031]
    assert out["timefreq"]["signal"] == {"sampling_rate_hz": None, "column": "accel", "label": "42"}
    assert out["simulation"] == {"dt_s": 2e-5, "linear": {"stable_delays_s": [0.0004]}}
    assert isinstance(out["stability"]["scan_points"], int)


def test_text_that_is_not_a_number_stays_text_and_is_named():
    with pytest.raises(ConfigError) as err:
        validate_config({"mode": {"natural_frequency_hz": "fast"}})
    assert err.value.key == "mode.natural_frequency_hz"
    assert "'fast' is not of type 'number'" in str(err.value) and "1e-3 <= value <= 1e6" in str(err.value)
    assert "3.0e+7" not in str(err.value)


def test_a_fractional_count_is_refused():
    with pytest.raises(ConfigError, match="stability.scan_points"):
        validate_config({"stability": {"scan_points": "10.5"}})


def test_config_yaml_holds_the_schema_defaults_and_nothing_else():
    """config/config.yaml documents the knobs; its values are the schema's defaults (one source)."""
    written = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert validate_config(written) == default_config()
    assert written == {k: default_config()[k] for k in written}


def test_the_schema_gives_every_key_a_default_and_a_description():
    root = load_schema()

    def walk(schema, defaults, where):
        for name, sub in schema.get("properties", {}).items():
            assert name in defaults, f"no default for {where}{name}"
            resolved = root["$defs"][sub["$ref"].split("/")[-1]] if "$ref" in sub else sub
            if resolved.get("type") == "object":
                walk(resolved, defaults[name], f"{where}{name}.")
            else:
                assert sub.get("description") or resolved.get("description"), f"{where}{name}"

    walk(root, default_config(), "")


def test_configured_quantities_have_no_default_in_the_library():
    """The schema is the only source: these dataclasses must be given every configured value."""
    for cls, names in (
        (Excitation, ("amplitude_m_s2", "start_s", "width_s")),
        (ContactSeparation, ("normal_force_N", "friction_coefficient", "modal_mass_kg")),
        (MapSpec, tuple(f.name for f in dataclasses.fields(MapSpec))),
    ):
        fields = {f.name: f for f in dataclasses.fields(cls)}
        for name in names:
            assert fields[name].default is dataclasses.MISSING, f"{cls.__name__}.{name}"


def test_default_specs_are_the_papers_setup():
    s = default_specs()
    assert s.mode == PAPER_MODE and s.is_paper_mode
    assert s.simulation.excitation == Excitation(100.0, 0.01, 1e-4)
    assert s.simulation.contact.contact == ContactSeparation(50.0, 0.3, 0.1)
    assert s.disappearance.falling.schedule == DelaySchedule.ramp(0.0003, 0.2, -1e-4, 0.00028)
    assert s.disappearance.falling.excitation.start_s == 0.05  # Sec. 4.2.2: excited at 0.05 s
    assert s.maps.map.dt_s == s.simulation.dt_s == 1e-5
    assert schema_default("simulation.contact.friction_coefficient") == 0.3


def test_another_mode_is_not_the_papers():
    s = build_specs({"mode": {"natural_frequency_hz": "1800.0"}})
    assert s.mode == ModeParameters(1800.0, 0.005, 3e7) and not s.is_paper_mode


@pytest.mark.parametrize(
    "config, key, fragment",
    [
        ({"disappearance": {"ramp_rate_s_per_s": 1e-4}}, "disappearance", "lead from tau_initial_s"),
        ({"maps": {"tau_min_s": 5e-6}}, "maps.tau_min_s", "simulation.dt_s"),
        ({"simulation": {"linear": {"stable_delays_s": [1e-6]}}}, "simulation.linear.stable_delays_s", "dt_s"),
        ({"simulation": {"preload": {"start_N": 300.0}}}, "simulation.preload", "start_N must be < stop_N"),
        (
            {"sweeps": {"coupling": {"start": -1.0, "stop": 1.0, "points": 5, "spacing": "log"}}},
            "sweeps.coupling",
            "log",
        ),
        ({"modes": {"chart_coupling_factor": 1.0}}, "modes.chart_coupling_factor", "1 < value"),
        ({"mode_shet": "x.tsv"}, "", "unknown config key(s) 'mode_shet'"),
    ],
)
def test_constraints_across_keys_name_the_key(config, key, fragment):
    with pytest.raises(ConfigError) as err:
        build_specs(config)
    assert err.value.key == key and fragment in str(err.value)


def test_later_files_override_earlier_ones(tmp_path):
    mine = tmp_path / "mine.yaml"
    mine.write_text("mode:\n  coupling_per_s2: 4e7\nsimulation:\n  contact:\n    normal_force_N: 80.0\n")
    s = load_specs(ROOT / "config" / "config.yaml", mine)
    assert s.mode == ModeParameters(1500.0, 0.005, 4e7)
    assert s.simulation.contact.contact == ContactSeparation(80.0, 0.3, 0.1)


@pytest.mark.parametrize(
    "config, key",
    [
        ({"mode": {"natural_frequency_hz": "nan"}}, "mode.natural_frequency_hz"),
        ({"stability": {"tau_max_s": float("nan")}}, "stability.tau_max_s"),  # YAML's .nan
        ({"simulation": {"linear": {"stable_delays_s": ["inf"]}}}, "simulation.linear.stable_delays_s"),
    ],
)
def test_non_finite_numbers_are_refused_by_name(config, key):
    with pytest.raises(ConfigError, match="must be a finite number") as err:
        validate_config(config)
    assert err.value.key == key


def test_signal_check_is_cached_while_the_file_and_settings_are_unchanged(tmp_path, monkeypatch):
    from squeal_delay.errors import SignalError
    from squeal_delay.pipeline.specs import SignalSpec

    t = np.arange(4000) / 10_000.0
    path = tmp_path / "rig.csv"
    path.write_text("t_s,v\n" + "".join(f"{a:.17g},{np.sin(2 * np.pi * 1500 * a):.17g}\n" for a in t))
    cache = tmp_path / "cache" / "check.json"
    spec = SignalSpec(str(path), "v", None, "rig")
    assert spec.checked_size(0.1, cache=cache, salt="a") == (4000, pytest.approx(10_000.0))
    calls = []
    original = SignalSpec.read
    monkeypatch.setattr(SignalSpec, "read", lambda self, m=0.0: calls.append(m) or original(self, m))
    assert spec.checked_size(0.1, cache=cache, salt="a")[0] == 4000 and calls == []  # not read again
    spec.checked_size(0.1, cache=cache, salt="b")  # another library: read again
    assert len(calls) == 1
    spec.checked_size(0.2, cache=cache, salt="b")  # another setting: read again
    assert len(calls) == 2
    path.write_text("t_s,v\n0.0,1.0\n")  # the file changed: read again, and its problem raised
    with pytest.raises(SignalError):
        spec.checked_size(0.1, cache=cache, salt="b")
    assert len(calls) == 3


def test_config_readme_holds_the_generated_reference_of_every_key():
    """config/README.md documents every key of the schema with the default a config really gets (checked
    against default_config(), which fills them by validation, not by reading the tables)."""
    from pathlib import Path

    from squeal_delay.pipeline.config import CONFIG_REFERENCE_MARK, config_reference, default_config

    readme = (Path(__file__).resolve().parents[2] / "config" / "README.md").read_text(encoding="utf-8")
    generated = readme.split(CONFIG_REFERENCE_MARK, 1)[1].lstrip("\n")
    assert generated == config_reference(), "out of date: run python -m squeal_delay.pipeline.config config/README.md"
    rows = {}
    for line in generated.splitlines():
        if line.startswith("| `"):
            cells = [c.strip() for c in line.strip("|").split(" | ")]
            rows[cells[0].strip("`")] = cells[2].strip("`")
    config = default_config()

    def leaves(node, path=()):
        if isinstance(node, dict) and node:
            for k, v in node.items():
                yield from leaves(v, (*path, k))
        else:
            yield ".".join(path), node

    values = dict(leaves(config))
    assert set(values) <= set(rows), sorted(set(values) - set(rows))
    for key, value in values.items():
        shown = rows[key]
        if value is None:
            assert shown == "null", key
        elif isinstance(value, bool):
            assert shown == str(value).lower(), key
        elif isinstance(value, int | float):
            assert float(shown) == value, key
        elif isinstance(value, str):
            assert shown == value, key


def test_a_job_unpickling_its_specs_loads_only_the_stages_they_hold(tmp_path):
    """A rule's job unpickles the specs it is given (Snakemake's script wrapper): for the mode and the stability
    scan, that loads neither the coupled models' nor the noise test's stages, nor YAML or the config's schema; for
    the campaign, the noise test's stage. Each costs a job's start-up 0.03-0.06 s."""
    import pickle
    import subprocess
    import sys

    s = default_specs()
    probe = (
        "import pickle, sys; specs = pickle.load(open(sys.argv[1], 'rb'));"
        "print(' '.join(sorted(m for m in sys.modules if m.startswith(('squeal_delay.', 'yaml', 'jsonschema')))))"
    )

    def loaded(specs):
        path = tmp_path / "specs.pickle"
        path.write_bytes(pickle.dumps(specs))
        out = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True, text=True, check=True)
        return set(out.stdout.split())

    light = loaded({"mode": s.mode, "stability": s.stability})
    assert "squeal_delay.model.mode" in light
    for heavy in ("squeal_delay.simulation.coupled_maps", "squeal_delay.campaign.noise_test", "yaml", "jsonschema"):
        assert heavy not in light
    assert "squeal_delay.campaign.noise_test" in loaded({"campaign": s.campaign})
