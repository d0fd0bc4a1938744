"""A test campaign: the recording sheet, each recording's events from files written by the formats' own
libraries, and each event matched to the mode sheet's onset frequencies."""

import numpy as np
import pytest
import soundfile as sf

from squeal_delay.campaign.recordings import Recording, match_modes, read_recording_sheet, recording_event_rows
from squeal_delay.errors import RecordingSheetError
from squeal_delay.signals.measured import EventSpec, RecordSpec, record_signal
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet

FS = 25600.0
TWO = RecordSpec((EventSpec(0.3, 0.6, 1730, 1700), EventSpec(1.2, 1.5, 3140, 3100, 12.0)), duration_s=2.0)
ONE = RecordSpec((EventSpec(-1.0, 5.0, 2530, 2500),), duration_s=1.0, seed=3)  # throughout
NONE = RecordSpec((), duration_s=1.0, seed=4)


def write_campaign(d):
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    two = record_signal(TWO)["value"]
    with TdmsWriter(str(d / "dyno.tdms")) as writer:
        props = {"wf_increment": 1 / FS}
        writer.write_segment(
            [
                GroupObject("Brake"),
                ChannelObject("Brake", "Pressure", np.ones_like(two) * 3.0, properties=props),
                ChannelObject("Brake", "Accel", two, properties=props),
            ]
        )
    one = record_signal(ONE)["value"]
    sf.write(str(d / "mic.flac"), np.stack([0.01 * one, 0.02 * one], axis=1), int(FS), subtype="PCM_24")
    t = np.arange(int(FS)) / FS
    none = record_signal(NONE)["value"]
    rows = "".join(f"{a * 1000:.6f};{b:.9f}\n".replace(".", ",") for a, b in zip(t, none))
    (d / "quiet.csv").write_text("Zeit [ms];Beschleunigung\n" + rows, encoding="cp1252")
    sheet = d / "recordings.tsv"
    sheet.write_text(
        "recording\tpath\tchannel\tlabel\tmode\n"
        f"dyno\t{d / 'dyno.tdms'}\tAccel\tdyno run 1\t\n"
        f"mic\t{d / 'mic.flac'}\t2\tcabin microphone\tm2500\n"
        f"quiet\t{d / 'quiet.csv'}\t\tno squeal\t\n"
    )
    return sheet


@pytest.mark.slow
def test_every_recording_is_read_and_its_events_found(tmp_path):
    recordings = read_recording_sheet(write_campaign(tmp_path))
    assert [r.name for r in recordings] == ["dyno", "mic", "quiet"]
    rows = {r.name: recording_event_rows(r) for r in recordings}
    assert [round(e["center_freq_hz"]) for e in rows["dyno"]] == [1700, 3100]
    assert rows["dyno"][1]["f_grow_hz"] == pytest.approx(3140.0, rel=2e-3)
    (mic,) = rows["mic"]
    assert mic["from_record_start"] and mic["to_record_end"] and mic["f_bounded_hz"] == pytest.approx(2500, rel=2e-3)
    assert rows["quiet"] == []


def test_events_are_matched_to_the_nearest_onset_frequency_or_the_given_mode(tmp_path):
    modes = tmp_path / "modes.tsv"
    modes.write_text(
        "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
        "m1500\t1500\t0.005\t3e7\n"  # onset at 1734.8 Hz (the paper's mode)
        "m2500\t2500\t0.005\t1e8\n"
        "quiet\t3000\t0.2\t1e5\n"  # no delay destabilizes it: never matched unless given
    )
    table = propensity_table(read_mode_sheet(modes))
    onset = dict(zip(table["mode"], table["onset_freq_hz"]))
    rows = [
        {"recording": "a", "center_freq_hz": 1700.0},
        {"recording": "a", "center_freq_hz": onset["m2500"] + 40.0},
        {"recording": "b", "center_freq_hz": 1700.0},
    ]
    matched = match_modes(rows, table, given={"b": "m2500"})
    assert [m["mode"] for m in matched] == ["m1500", "m2500", "m2500"]
    assert matched[1]["freq_diff_hz"] == pytest.approx(40.0)
    assert matched[2]["mode_given"] and not matched[0]["mode_given"]
    assert all(m["mode_delay_unstable"] for m in matched)


@pytest.mark.parametrize(
    "rows, problem",
    [
        ("a\tx.csv\n", "missing column(s) 'path'"),
        ("recording\tpath\na\tx.csv\na\ty.csv\n", "'a' is also the name of row 1"),
        ("recording\tpath\tchannel\tcolumn\na\tx.csv\t1\tv\n", "both 'channel' and 'column'"),
        ("recording\tpath\ttime_unit\na\tx.csv\th\n", "column 'time_unit'"),
        ("recording\tpath\tsampling_rate_hz\na\tx.npy\tfast\n", "text where a number belongs"),
        ("recording\tpath\tmode\na\tx.csv\tm9\n", "'m9' is not a mode of the mode sheet"),
        ("recording\tpath\na b\tx.csv\n", "column 'recording'"),
        ("recording\tpath\tquantity\na\tx.wav\tvelocity\n", "column 'quantity'"),
        ("recording\tpath\tquantity\ttrigger_channel\na\tx.wav\tsound_pressure\tp\n", "without 'trigger_above'"),
        ("recording\tpath\tquantity\ttrigger_above\na\tx.wav\tsound_pressure\t1\n", "without 'trigger_channel'"),
        ("recording\tpath\trig\na\tx.wav\tcorner\n", "column 'rig' is for a record of sound pressure"),
        ("recording\tpath\tquantity\tspeed_channel\na\tx.wav\tacceleration\tv\n", "'speed_channel' is for"),
        ("recording\tpath\tquantity\trig\na\tx.wav\tsound_pressure\tcar\n", "column 'rig'"),
        ("recording\tpath\tsensitivity\na\tx.wav\t0\n", "column 'sensitivity'"),
        ("recording\tpath\tsensitivity\na\tx.wav\t1e300\n", "column 'sensitivity'"),
    ],
)
def test_a_bad_recording_sheet_is_named_by_row_and_column(tmp_path, rows, problem):
    sheet = tmp_path / "recordings.tsv"
    sheet.write_text(rows if rows.startswith("recording") else "recording\n" + rows)
    with pytest.raises(RecordingSheetError, match=problem.replace("(", r"\(").replace(")", r"\)")):
        read_recording_sheet(sheet, mode_names=("m1", "m2"))


@pytest.mark.slow
def test_the_stand_in_campaign_is_deterministic_and_holds_its_stated_events(tmp_path):
    from squeal_delay.campaign.recordings import STAND_IN_CAMPAIGN, write_stand_in_campaign

    text = write_stand_in_campaign(tmp_path / "a")
    write_stand_in_campaign(tmp_path / "b")
    for _, file, *_ in STAND_IN_CAMPAIGN:
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes(), file
    (tmp_path / "a" / "recordings.tsv").write_text(text)
    records = {name for name, *_ in STAND_IN_CAMPAIGN}  # the J2521 sections are judged by application: test_noise_test
    sheet = read_recording_sheet(tmp_path / "a" / "recordings.tsv")
    found = {r.name: recording_event_rows(r) for r in sheet if r.name in records}
    assert records <= {r.name for r in sheet}
    for name, _, _, _, spec in STAND_IN_CAMPAIGN:
        assert [round(e["center_freq_hz"]) for e in found[name]] == [round(e.f_bounded_hz) for e in spec.events]


def test_the_noise_columns_are_read_as_given(tmp_path):
    sheet = tmp_path / "recordings.tsv"
    sheet.write_text(
        "recording\tpath\tchannel\tquantity\tsensitivity\ttrigger_channel\ttrigger_above\tpressure_channel\t"
        "speed_channel\ttemperature_channel\trig\n"
        "d\tdyno.tdms\tmic\tsound_pressure\t0.05\tp\t2.5\tp\tv\tT\tno_corner\n"
        "e\tpad.wav\t1\t\t0.01\t\t\t\t\t\t\n"
    )
    d, e = read_recording_sheet(sheet)
    assert (d.quantity, d.sensitivity, d.trigger_channel, d.trigger_above, d.rig) == (
        "sound_pressure", 0.05, "p", 2.5, "no_corner"
    )  # fmt: skip
    assert d.conditions == {"pressure": "p", "speed": "v", "temperature": "T"}
    assert (e.quantity, e.sensitivity, e.trigger_channel, e.rig, e.conditions) == (
        "acceleration",
        0.01,
        None,
        "corner",
        {},
    )


def test_an_accelerometer_in_volts_is_read_in_m_s2(tmp_path):
    """A WAV of no unit with the sheet's 10 mV/(m/s^2): the events' level is the acceleration's."""
    spec = RecordSpec((EventSpec(0.3, 0.7, 1730.0, 1700.0),), duration_s=1.0, seed=7)
    x = record_signal(spec)["value"]
    sf.write(str(tmp_path / "pad.wav"), 0.01 * x, int(spec.sampling_rate_hz), subtype="FLOAT")
    volts = Recording("v", str(tmp_path / "pad.wav"), "1")
    calibrated = Recording("c", str(tmp_path / "pad.wav"), "1", sensitivity=0.01)
    assert np.allclose(calibrated.read().values, volts.read().values / 0.01, rtol=1e-6)
    assert calibrated.read().unit == "m/s^2"
    (a,), (b,) = recording_event_rows(volts), recording_event_rows(calibrated)
    assert b["peak_level"] == pytest.approx(a["peak_level"] / 0.01, rel=1e-6)
    assert b["center_freq_hz"] == a["center_freq_hz"]
