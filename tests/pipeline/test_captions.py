"""The captions: one source (workflow/report/<name>.rst) rendered with the configuration the figures were made with."""

from pathlib import Path

import pytest
import yaml

from squeal_delay.pipeline.captions import read_captions, render_caption
from squeal_delay.pipeline.config import validate_config

ROOT = Path(__file__).resolve().parents[2]
CAPTIONS = ROOT / "workflow" / "report"


def config(**simulation_linear):
    raw = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    raw["simulation"]["linear"].update(simulation_linear)
    return validate_config(raw)


def test_a_caption_states_the_configured_value_with_every_digit():
    text = read_captions(CAPTIONS, ["fig12", "fig13"], config(unstable_delays_s=[0.00029123456, 0.0004]))
    assert "tau = 0.00029123456, 0.0004 s" in text["fig12"]
    assert "tau = 0.00029, 0.00082 s" in text["fig13"]  # the default stable delays, as the config writes them


def test_every_reported_item_has_a_caption_that_renders():
    names = sorted(p.stem for p in CAPTIONS.glob("*.rst") if p.stem != "workflow")
    text = read_captions(CAPTIONS, names, config())
    assert len(names) >= 30
    assert all(text[name] and "{{" not in text[name] for name in names)


def test_render_caption_is_jinja_as_snakemake_reads_it():
    assert render_caption("N0 = {{ snakemake.config.a.b }} N\n", {"a": {"b": 1e-05}}) == "N0 = 1e-05 N"
    assert render_caption("{% if snakemake.config.x %}yes{% endif %}", {"x": True}) == "yes"


def test_a_caption_naming_a_missing_key_fails_naming_its_file(tmp_path):
    (tmp_path / "figx.rst").write_text("at {{ snakemake.config.no_such_key }} s")
    with pytest.raises(ValueError, match="figx.rst"):
        read_captions(tmp_path, ["figx"], {"mode": {}})


def test_every_caption_is_clean_restructuredtext_for_snakemake_s_report():
    """snakemake --report passes each rendered caption through docutils: a stray |x| or *x* would be markup."""
    from docutils.core import publish_parts

    names = sorted(p.stem for p in CAPTIONS.glob("*.rst"))
    for name, text in read_captions(CAPTIONS, names, config()).items():
        body = publish_parts(text, writer="html", settings_overrides={"halt_level": 2, "report_level": 5})
        assert "system-message" not in body["body"], name
