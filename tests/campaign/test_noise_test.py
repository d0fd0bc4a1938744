"""A noise test over a campaign (squeal_delay.campaign.noise_test): the stand-in campaign's sheet as the pipeline
reads it, each sound-pressure recording's applications against the recipe's truth, squeals matched to modes,
and the occurrence against counts made by hand."""

import math

import numpy as np
import pytest

from squeal_delay.campaign.j2521 import APPLICATION_S, RAMP_S, SECTIONS, write_stand_in_test
from squeal_delay.campaign.noise_test import (
    APPLICATION_TABLE_COLUMNS,
    NoiseTestSpec,
    campaign_occurrence,
    gather_application_tables,
    match_squeals,
    open_noise_record,
    recording_application_rows,
)
from squeal_delay.campaign.recordings import Recording, read_recording_sheet, write_stand_in_campaign
from squeal_delay.errors import InputError, RecordingSheetError
from squeal_delay.io import write_csv


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """The stand-in campaign as the pipeline writes it, its sheet read back, and the noise test's truth."""
    folder = tmp_path_factory.mktemp("campaign")
    (folder / "recordings.tsv").write_text(write_stand_in_campaign(folder))
    truths = write_stand_in_test(folder)  # the same bytes again, and the recipe's truth
    sheet = read_recording_sheet(folder / "recordings.tsv")
    rows = [row for r in sheet if r.quantity == "sound_pressure" for row in recording_application_rows(r)]
    return folder, sheet, truths, rows


def _mean_pressure(nominal_bar: float, trigger_bar: float) -> float:
    """The brake pressure's mean over an application as the trigger cuts it: a plateau at the nominal pressure
    between linear ramps of RAMP_S, the span starting and ending where the pressure passes the trigger level."""
    cut = trigger_bar / nominal_bar * RAMP_S  # of each ramp, the part below the trigger
    span = APPLICATION_S - 2 * cut
    integral = nominal_bar * (APPLICATION_S - 2 * RAMP_S) + 2 * (RAMP_S - cut) * (nominal_bar + trigger_bar) / 2
    return integral / span


def test_the_stand_in_sheet_names_its_sound_pressure_sections(campaign):
    _, sheet, _, _ = campaign
    noise = [r for r in sheet if r.quantity == "sound_pressure"]
    assert [r.name for r in noise] == [s[0] for s in SECTIONS]
    assert all(r.trigger_channel == "pressure_bar" and r.trigger_above == 1.0 and r.rig == "corner" for r in noise)
    assert sum(r.quantity == "acceleration" for r in sheet) == 5


def test_every_application_is_judged_as_the_recipe_says(campaign):
    _, _, truths, rows = campaign
    assert len(rows) == len(truths) == 16
    nominal = {s[0]: s[4] for s in SECTIONS}
    for row, t in zip(rows, truths):
        assert (row["recording"], row["application"]) == (t.section, t.application)
        assert abs(row["start_s"] - t.start_s) <= 0.05 and abs(row["end_s"] - t.end_s) <= 0.05
        assert row["class"] == t.klass and row["squeal"] == (t.klass == "squeal"), t
        if t.level_dBA is not None:
            assert row["peak_level_dBA"] == pytest.approx(t.level_dBA, abs=1.0), t
            assert row["freq_hz"] == pytest.approx(t.freq_hz, rel=0.01), t
        assert row["pressure_mean"] == pytest.approx(_mean_pressure(nominal[t.section], 1.0), rel=2e-3)
        assert row["speed_at_start"] == pytest.approx(t.speed_kph_at_start, abs=1.0)
        assert row["temperature_at_start"] == t.temperature_C
        assert (row["pressure_unit"], row["speed_unit"], row["temperature_unit"]) == ("bar", "km/h", "degC")
        if row["squeal"]:  # the paper's Sec. 5 metrics on the squeal's span: a steady tone, bounded at its pitch
            assert row["f_bounded_hz"] == pytest.approx(t.freq_hz, rel=1e-3), t
        else:
            assert row["f_bounded_hz"] is None
    assert sum(r["squeal"] for r in rows) == 7


def test_the_table_round_trips_through_its_csv(campaign, tmp_path):
    _, _, _, rows = campaign
    write_csv(tmp_path / "a.csv", APPLICATION_TABLE_COLUMNS, rows)
    back = gather_application_tables([tmp_path / "a.csv"])
    assert len(back) == len(rows)
    for a, b in zip(rows, back):
        for k in APPLICATION_TABLE_COLUMNS:
            if isinstance(a[k], float):
                assert b[k] == a[k], k  # all digits kept
            else:
                assert b[k] == a[k] or (a[k] is None and b[k] is None), k


def test_the_stand_in_test_occurrence_is_the_recipes(campaign):
    _, _, truths, rows = campaign
    table = campaign_occurrence(rows, NoiseTestSpec(temperature_bins=(100.0, 200.0, 315.0)))
    overall = table[0]
    assert (overall["applications"], overall["squeals"], overall["occurrence_percent"]) == (16, 7, 43.75)
    by_section = {r["name"]: (r["applications"], r["squeals"]) for r in table if r["scope"] == "recording"}
    assert by_section == {
        s[0]: (len(s[6]), sum(t.section == s[0] and t.klass == "squeal" for t in truths)) for s in SECTIONS
    }
    hot = [r for r in table if r["scope"] == "temperature"]
    cool = [t for t in truths if t.temperature_C < 200]
    assert [(r["low"], r["high"], r["applications"], r["unit"]) for r in hot] == [
        (100.0, 200.0, len(cool), "degC"),
        (200.0, 315.0, 16 - len(cool), "degC"),
    ]
    bands = [r for r in table if r["scope"] == "third_octave_hz"]
    squeal_freqs = [t.freq_hz for t in truths if t.klass == "squeal"]
    for r in bands:  # each squeal in the band of its tone
        assert r["squeals"] == sum(r["low"] <= f < r["high"] for f in squeal_freqs)
    assert sum(r["squeals"] for r in bands) == 7


def _row(recording, squeal, freq_hz=None, **extra):
    return {"recording": recording, "squeal": squeal, "freq_hz": freq_hz, "rig": "corner"} | extra


PROPENSITY = {"mode": ["low", "never", "high"], "onset_freq_hz": [1000.0, math.nan, 2000.0]}


def test_a_squeal_takes_the_nearest_onset_frequency_and_is_matched_within_the_tolerance():
    rows = [
        _row("r", True, 1050.0),  # 5 % above "low"
        _row("r", True, 1300.0),  # 30 % above "low", nearer it than "high"
        _row("r", True, 1900.0),  # 5 % below "high"
        _row("r", False, 1500.0),  # not a squeal: no mode
        _row("g", True, 1900.0),  # its sheet names "never", which no delay destabilizes
    ]
    out = match_squeals(rows, PROPENSITY, 0.1, given={"g": "never"})
    got = [(r["mode"], r["mode_matched"], r["mode_given"]) for r in out]
    assert got == [
        ("low", True, False),
        ("low", False, False),
        ("high", True, False),
        (None, None, None),
        ("never", False, True),
    ]
    assert out[0]["freq_diff_hz"] == pytest.approx(50.0) and out[0]["freq_diff_rel"] == pytest.approx(0.05)
    assert out[2]["freq_diff_rel"] == pytest.approx(-0.05)
    assert out[4]["mode_onset_freq_hz"] is None
    assert [r["mode_matched"] for r in match_squeals(rows[:3], PROPENSITY, 0.04)] == [False, False, False]
    with pytest.raises(InputError, match="tolerance"):
        match_squeals(rows, PROPENSITY, 0.0)


def test_conditions_are_binned_by_hand_counts_and_the_last_bin_is_closed():
    rows = [
        _row("a", True, 2000.0, pressure_mean=5.0, pressure_unit="bar"),
        _row("a", False, None, pressure_mean=10.0, pressure_unit="bar"),
        _row("b", True, 3000.0, pressure_mean=15.0, pressure_unit="bar"),
        _row("b", True, 3100.0, pressure_mean=20.0, pressure_unit="bar"),
    ]
    table = campaign_occurrence(rows, NoiseTestSpec(pressure_bins=(0.0, 10.0, 20.0)))
    bins = [(r["low"], r["high"], r["applications"], r["squeals"]) for r in table if r["scope"] == "pressure"]
    assert bins == [(0.0, 10.0, 1, 1), (10.0, 20.0, 3, 2)]
    auto = [r for r in campaign_occurrence(rows, NoiseTestSpec(auto_bins=3)) if r["scope"] == "pressure"]
    assert [(r["low"], r["high"], r["applications"]) for r in auto] == [
        (5.0, 10.0, 1),
        (10.0, 15.0, 1),
        (15.0, 20.0, 2),
    ]
    band = next(r for r in table if r["scope"] == "third_octave_hz" and r["low"] <= 3000.0 < r["high"])
    assert (band["squeals"], band["occurrence_percent"]) == (2, 50.0)  # 3000 and 3100 Hz share the 3.15k band
    assert [r["squeals"] for r in table if r["scope"] == "recording"] == [1, 2]
    rows[3]["pressure_unit"] = "Pa"
    with pytest.raises(InputError, match="different units"):
        campaign_occurrence(rows)


def test_a_test_without_applications_has_an_empty_occurrence():
    table = campaign_occurrence([])
    assert table == [
        {"scope": "overall", "name": "", "low": None, "high": None, "unit": "", "applications": 0, "squeals": 0,
         "occurrence_percent": None}
    ]  # fmt: skip


def test_a_recording_whose_channels_do_not_fit_is_named_by_its_column(campaign):
    folder, sheet, _, _ = campaign
    drag = next(r for r in sheet if r.name == "drag_50kph")
    for change, column, said in (
        ({"trigger_channel": "brake"}, "trigger_channel", "brake"),
        ({"speed_channel": "velocity"}, "speed_channel", "velocity"),
        ({"sensitivity": 0.05}, "sensitivity", "takes no sensitivity"),
        ({"quantity": "acceleration"}, "quantity", "only sound pressure"),
    ):
        bad = Recording(**(vars(drag) | change))
        with pytest.raises(RecordingSheetError, match=said) as err:
            open_noise_record(bad)
        assert err.value.parameter == column and "drag_50kph" in str(err.value)


def test_a_microphone_in_volts_is_calibrated_by_the_sheets_sensitivity(tmp_path):
    """A WAV in volts (no unit in the file): 94 dB re 20 uPa (1 Pa rms) at 1 kHz through 50 mV/Pa."""
    import soundfile as sf

    rate = 48000
    t = np.arange(2 * rate) / rate
    volts = 0.05 * math.sqrt(2) * np.sin(2 * np.pi * 1000.0 * t)
    sf.write(str(tmp_path / "cal.wav"), volts, rate, subtype="FLOAT")
    rec = Recording("cal", str(tmp_path / "cal.wav"), "1", quantity="sound_pressure", sensitivity=0.05)
    (row,) = recording_application_rows(rec)
    assert row["peak_level_dBA"] == pytest.approx(94.0, abs=0.05)  # A(1 kHz) = 0 dB
    assert row["freq_hz"] == pytest.approx(1000.0, abs=0.5) and row["class"] == "low_frequency"
