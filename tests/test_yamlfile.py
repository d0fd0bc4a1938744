"""Config files read strictly: what YAML would get silently wrong is refused, naming the key and the lines."""

import os
from pathlib import Path

import pytest
import yaml

from squeal_delay.errors import ConfigError
from squeal_delay.yamlfile import check_config_text, read_config_file


def test_a_key_given_twice_is_refused_with_both_lines():
    text = "mode:\n  natural_frequency_hz: 1800.0\nstability: {tau_max_s: 0.003}\nmode:\n  damping_ratio: 0.01\n"
    assert yaml.safe_load(text)["mode"] == {"damping_ratio": 0.01}  # what YAML alone does: the first is dropped
    with pytest.raises(ConfigError, match=r"config key 'mode' is given twice, on lines 1 and 4"):
        check_config_text(text, "c.yaml")


def test_a_nested_key_given_twice_names_its_path():
    with pytest.raises(ConfigError, match=r"'simulation.contact.delay_s' is given twice, on lines 3 and 4"):
        check_config_text("simulation:\n  contact:\n    delay_s: 0.0003\n    delay_s: 0.0004\n", "c.yaml")


# YAML 1.1 reads 01500 as octal; 0800 is no octal, so it is text, which the schema's coercion then takes for 800
@pytest.mark.parametrize("written, yaml_reads", [("01500", 832), ("0700", 448), ("0800", "0800"), ("-007", -7)])
def test_a_zero_padded_number_is_refused(written, yaml_reads):
    text = f"mode:\n  natural_frequency_hz: {written}\n"
    assert yaml.safe_load(text)["mode"]["natural_frequency_hz"] == yaml_reads  # YAML 1.1, as Snakemake reads it
    with pytest.raises(ConfigError, match=rf"'mode.natural_frequency_hz' = {written} \(line 2\) has a leading zero"):
        check_config_text(text, "c.yaml")


# YAML 1.1 reads 15:00 as base 60 (900): a frequency or a duration written as a clock reads as another number
@pytest.mark.parametrize("written, yaml_reads", [("15:00", 900), ("1:30.5", 90.5), ("-1:00:00", -3600)])
def test_a_base_60_number_is_refused(written, yaml_reads):
    text = f"mode:\n  natural_frequency_hz: {written}\n"
    assert yaml.safe_load(text)["mode"]["natural_frequency_hz"] == yaml_reads
    with pytest.raises(ConfigError, match=rf"'mode.natural_frequency_hz' = {written} \(line 2\) is a base-60 number"):
        check_config_text(text, "c.yaml")
    assert check_config_text(f"report:\n  title: '{written}'\n", "c.yaml") == {"report": {"title": written}}


@pytest.mark.parametrize(
    "text, expected",
    [
        ("mode: {natural_frequency_hz: 1500, damping_ratio: 0.005}\n", {"natural_frequency_hz": 1500}),
        ("a: 0\nb: 0.5\nc: '01500'\nd: 0x1F\n", None),
        ("# comments only\n", None),
        ("", None),
    ],
)
def test_a_clean_file_reads_as_yaml_does(text, expected):
    data = check_config_text(text, "c.yaml")
    assert data == (yaml.safe_load(text) or {})
    if expected is not None:
        assert data["mode"]["natural_frequency_hz"] == expected["natural_frequency_hz"]


def test_the_bundled_config_reads_as_pure_python_yaml_reads_it():
    """libyaml's loader (used where PyYAML has it) gives the values PyYAML's own parser gives, for every key."""
    path = Path(__file__).resolve().parents[1] / "config" / "config.yaml"
    assert read_config_file(path) == yaml.load(path.read_text(), Loader=yaml.SafeLoader)


def test_a_date_that_does_not_exist_is_refused_by_name():
    """YAML reads 2001-02-30 as a date and fails (a ValueError, a traceback before): refused, naming the file."""
    with pytest.raises(ConfigError, match=r"^c\.yaml: a value YAML cannot read \(day is out of range for month\)"):
        check_config_text("report:\n  title: 2001-02-30\n", "c.yaml")
    assert check_config_text("report:\n  title: '2001-02-30'\n", "c.yaml") == {"report": {"title": "2001-02-30"}}


@pytest.mark.parametrize("text", ["42\n", "~\n", "- a\n- b\n"])
def test_a_file_not_holding_a_mapping_is_refused_by_name(text):
    with pytest.raises(ConfigError, match=r"^c\.yaml: a config file holds a mapping"):
        check_config_text(text, "c.yaml")


def test_files_that_are_not_regular_utf8_yaml_are_refused_by_name(tmp_path):
    (tmp_path / "latin1.yaml").write_bytes("report: {title: 'M\xf6de'}\n".encode("latin-1"))
    os.mkfifo(tmp_path / "fifo.yaml")
    for name, problem in [("latin1.yaml", "not UTF-8"), ("fifo.yaml", "not a regular file"), ("no.yaml", "no such")]:
        with pytest.raises(ConfigError, match=problem):
            read_config_file(tmp_path / name)
    with pytest.raises(ConfigError, match="not a regular file"):
        read_config_file(tmp_path)
