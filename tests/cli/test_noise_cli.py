"""squeal-delay noise through the real command line, on files written by the tools rigs use (npTDMS, soundfile)."""

import csv
import io
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli_runs import in_process

from squeal_delay.signals.levels import a_weighting_db

BIN = Path(sys.executable).parent / "squeal-delay"
RATE = 51200


def run(*args, cwd, real=False):
    """``noise`` through the console script (``real``) or its main in this process (tests/cli_runs.py)."""
    if not real:
        return in_process(["noise", *args], cwd)
    return subprocess.run([str(BIN), "noise", *args], cwd=cwd, capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    """A dynamometer record in TDMS, as a LabVIEW rig writes it through npTDMS: a microphone in V (50 mV/Pa) and
    brake pressure in bar, four applications (a 3.1 kHz squeal, broadband noise, a 900 Hz moan, a quiet 12.5 kHz
    tone); and the microphone alone as a float WAV in Pa."""
    import soundfile
    from nptdms import ChannelObject, TdmsWriter

    folder = tmp_path_factory.mktemp("rig")
    rng = np.random.default_rng(2)
    n = 20 * RATE
    t = np.arange(n) / RATE
    p = rng.standard_normal(n) * 0.002
    pressure = np.zeros(n)
    for start, length, f, rms in ((1, 3, 3100, 0.2), (6, 3, None, 0.3), (11, 3, 900, 0.2), (15, 3, 12500, 0.1)):
        a, b = start * RATE, (start + length) * RATE
        pressure[a:b] = 12.0
        tt = t[a:b] - start
        p[a:b] += rms * math.sqrt(2) * np.sin(2 * np.pi * f * tt) if f else rms * rng.standard_normal(b - a)
    with TdmsWriter(folder / "dyno.tdms") as writer:
        writer.write_segment(
            [
                ChannelObject("rig", "mic", 0.05 * p, properties={"wf_increment": 1 / RATE, "unit_string": "V"}),
                ChannelObject("rig", "pressure", pressure, properties={"wf_increment": 1 / RATE, "unit_string": "bar"}),
                ChannelObject("short", "pressure", pressure[:1000], properties={"wf_increment": 1 / RATE}),
                ChannelObject("pa", "mic", p, properties={"wf_increment": 1 / RATE, "unit_string": "Pa"}),
                ChannelObject("rig", "speed_kph", 100.0 - 4.0 * t, properties={"wf_increment": 1 / RATE}),
                ChannelObject("rig", "temp_C", np.full(n, 150.0), properties={"wf_increment": 1 / RATE}),
            ]
        )
    from asammdf import MDF, Signal

    with MDF(version="4.10") as mdf:  # an ASAM MDF4 logger's file, the microphone in Pa as its channel says
        mdf.append([Signal(p[: 5 * RATE], np.arange(5 * RATE) / RATE, name="mic", unit="Pa")])
        mdf.save(folder / "dyno.mf4", overwrite=True)
    soundfile.write(folder / "squeal.wav", p[RATE : 4 * RATE].astype(np.float32), RATE, subtype="FLOAT")
    return folder


def test_a_tdms_record_gives_its_applications_and_occurrence(rig):
    proc = run(
        "dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05", "--trigger-channel", "rig/pressure",
        "--trigger-above", "5", "--format", "json", cwd=rig, real=True,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    apps = out["applications"]
    assert [a["class"] for a in apps] == ["squeal", "broadband", "low_frequency", "quiet"]
    assert [round(a["start_s"], 2) for a in apps] == [1.0, 6.0, 11.0, 15.0]
    assert [a["squeal"] for a in apps] == [True, False, False, False]
    # 0.2 Pa rms is 80.0 dB; the A-weighting (tested against IEC 61672-1's table) adds 1.2 dB at 3.1 kHz
    assert apps[0]["peak_level_dBA"] == pytest.approx(20 * math.log10(0.2 / 20e-6) + a_weighting_db(3100.0), abs=0.1)
    assert apps[0]["freq_hz"] == pytest.approx(3100.0, rel=1e-3) and apps[1]["freq_hz"] is None
    assert out["occurrence_percent"] == 25.0
    # a squeal keeps the paper's six time-frequency metrics (Sec. 5); a steady tone is bounded at its pitch
    assert apps[0]["metrics"]["f_bounded_hz"] == pytest.approx(3100.0, rel=1e-3)
    assert all("metrics" not in a for a in apps[1:])
    table = run(
        "dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05", "--trigger-channel", "rig/pressure",
        "--trigger-above", "5", cwd=rig,
    )  # fmt: skip
    assert table.returncode == 0 and "occurrence: 25.0% of the applications squeal" in table.stdout


def test_a_channel_whose_file_names_its_unit_is_read_in_it(rig):
    """TDMS unit_string and MDF4 channel units: Pa is used as it is; V needs the sensitivity; bar is no sound."""
    levels = []
    for args in (
        ["dyno.tdms", "--channel", "pa/mic"],
        ["dyno.mf4", "--channel", "mic"],
        ["dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05"],
    ):
        proc = run(*args, "--format", "csv", cwd=rig)  # the table: JSON adds the metrics, 30 s on a 20 s record
        assert proc.returncode == 0, proc.stderr
        levels.append(float(next(csv.DictReader(io.StringIO(proc.stdout)))["peak_level_dBA"]))
    assert levels[0] == pytest.approx(levels[2], abs=1e-9) and levels[1] == pytest.approx(levels[2], abs=1e-6)
    for args, named in (
        (["--channel", "rig/mic"], "unit V: give the microphone's sensitivity"),
        (["--channel", "pa/mic", "--sensitivity-V-per-Pa", "0.05"], "takes no sensitivity"),
        (["--channel", "rig/pressure"], "unit 'bar'"),
    ):
        proc = run("dyno.tdms", *args, cwd=rig)
        assert proc.returncode == 2 and named in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_the_noise_matrix_is_drawn_where_asked(rig):
    proc = run("squeal.wav", "--figure", "matrix.png", cwd=rig)
    assert proc.returncode == 0, proc.stderr
    assert (rig / "matrix.png").stat().st_size > 10_000 and (rig / "matrix.svg").stat().st_size > 10_000
    assert "3.15k" in (rig / "matrix.svg").read_text()  # the bands by their nominal names
    bad = run("squeal.wav", "--figure", "matrix.pdf", cwd=rig)
    assert bad.returncode == 2 and "--figure" in bad.stderr and not (rig / "matrix.pdf").exists()


def test_a_record_too_short_to_judge_a_tone_exits_2(rig):
    import soundfile

    tone = 0.1 * np.sin(2 * np.pi * 3000 * np.arange(200) / 48000)
    soundfile.write(rig / "tiny.wav", tone.astype(np.float32), 48000, subtype="FLOAT")
    proc = run("tiny.wav", cwd=rig)
    assert proc.returncode == 2 and "shorter than the 0.5 s" in proc.stderr, proc.stderr


def test_each_application_carries_its_conditions(rig):
    """Speed falling 4 km/h a second from 100 and a steady 150 C: at an application's start (s) the speed is
    100 - 4 s, its mean over the application 100 - 4 (s + length / 2)."""
    proc = run(
        "dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05", "--trigger-channel", "rig/pressure",
        "--trigger-above", "5", "--condition-channel", "rig/speed_kph", "--condition-channel", "rig/temp_C",
        "--format", "json", cwd=rig,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    for app, start in zip(json.loads(proc.stdout)["applications"], (1, 6, 11, 15)):
        assert app["rig_speed_kph_at_start"] == pytest.approx(100 - 4 * start, abs=1e-9)
        assert app["rig_speed_kph_mean"] == pytest.approx(100 - 4 * (start + 1.5), abs=1e-4)
        assert app["rig_temp_C_at_start"] == app["rig_temp_C_mean"] == 150.0
    csv = run(
        "dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05", "--trigger-channel", "rig/pressure",
        "--trigger-above", "5", "--condition-channel", "rig/speed_kph", "--format", "csv", cwd=rig,
    )  # fmt: skip
    assert csv.stdout.splitlines()[0].endswith(",tone_level_dBA,rig_speed_kph_at_start,rig_speed_kph_mean")


def test_without_a_trigger_a_wav_file_is_one_application_in_pascal(rig):
    proc = run("squeal.wav", "--format", "csv", cwd=rig)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("application,start_s,end_s,class,squeal,peak_level_dBA")
    assert len(lines) == 2 and ",squeal,true," in lines[1]


@pytest.mark.parametrize(
    "args, option, named",
    [
        (["--trigger-channel", "rig/pressure"], "--trigger-above", "go together"),
        (["--band-hz", "abc"], "--band-hz", "two frequencies"),
        (["--band-hz", "5000,1000"], "--band-hz", "0 < LO < HI"),
        (["--trigger-channel", "rig/nothing", "--trigger-above", "1"], "--trigger-channel", "nothing"),
        (
            ["--trigger-channel", "short/pressure", "--trigger-above", "1"],
            "--trigger-channel",
            "share one clock",
        ),
        (["--threshold-dBA", "nan"], "--threshold-dBA", "finite"),
        (["--sensitivity-V-per-Pa", "0"], "--sensitivity-V-per-Pa", "> 0"),
        (["--sensitivity-V-per-Pa", "1e300"], "--sensitivity-V-per-Pa", "1e-12 .. 1e6"),
        (
            ["--trigger-channel", "rig/pressure", "--trigger-above", "1", "--min-length-s", "0.1"],
            "--min-length-s",
            "at least the 0.5 s",
        ),
    ],
)
def test_a_bad_option_exits_2_naming_it(rig, args, option, named):
    proc = run("dyno.tdms", "--channel", "rig/mic", "--sensitivity-V-per-Pa", "0.05", *args, cwd=rig)  # last wins
    assert proc.returncode == 2, proc.stderr
    assert named in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_a_record_longer_than_memory_reads_is_streamed_under_a_2_gb_limit(tmp_path):
    """A 4-minute stereo WAV at 51.2 kHz (1.2e7 frames, past the 1e7 samples any reader loads at once), the
    microphone in channel 1 and brake pressure in channel 2, written by soundfile a block at a time: judged under a
    2 GB address-space limit, its 16 applications found and its squeals measured."""
    import resource

    import soundfile

    rate, seconds = 51200, 240
    path = tmp_path / "long.wav"
    with soundfile.SoundFile(path, "w", rate, 2, subtype="FLOAT") as handle:
        rng = np.random.default_rng(0)
        for second in range(seconds):
            t = second + np.arange(rate) / rate
            applied = (second % 15) in range(2, 7)  # 5 s of brake every 15 s
            p = 0.002 * rng.standard_normal(rate)
            if applied and second % 30 < 15:  # every other application squeals at 2.5 kHz, 0.2 Pa rms
                p += 0.2 * math.sqrt(2) * np.sin(2 * np.pi * 2500.0 * t)
            handle.write(np.column_stack([p, np.full(rate, 8.0 if applied else 0.0)]).astype(np.float32))

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    proc = subprocess.run(
        [str(BIN), "noise", str(path), "--channel", "1", "--trigger-channel", "2", "--trigger-above", "4",
         "--format", "json"],
        capture_output=True, text=True, timeout=600, preexec_fn=limit,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout)
    apps = out["applications"]
    assert len(apps) == 16 and [round(a["start_s"]) for a in apps[:3]] == [2, 17, 32]
    assert [a["squeal"] for a in apps] == [i % 2 == 0 for i in range(16)]
    level = 20 * math.log10(0.2 / 20e-6) + float(a_weighting_db(2500.0))
    assert all(a["peak_level_dBA"] == pytest.approx(level, abs=0.1) for a in apps if a["squeal"])
    assert out["occurrence_percent"] == 50.0


def test_a_long_tdms_record_is_streamed_under_a_2_gb_limit(tmp_path):
    """A 4-minute TDMS record as a rig writes it, a segment a second (npTDMS): the microphone in Pa and the brake
    pressure, past the whole-file readers' 1e7 samples, judged under a 2 GB address-space limit."""
    import resource

    from nptdms import ChannelObject, TdmsWriter

    rate, seconds = 51200, 240
    rng = np.random.default_rng(0)
    with TdmsWriter(tmp_path / "long.tdms") as writer:
        for second in range(seconds):
            t = second + np.arange(rate) / rate
            applied = (second % 20) in range(5, 10)
            p = 0.002 * rng.standard_normal(rate)
            if applied and second % 40 < 20:
                p += 0.2 * math.sqrt(2) * np.sin(2 * np.pi * 4000.0 * t)
            props = {"wf_increment": 1 / rate}
            writer.write_segment(
                [
                    ChannelObject("rig", "mic", p.astype(np.float32), properties=props | {"unit_string": "Pa"}),
                    ChannelObject("rig", "pressure", np.full(rate, 9.0 if applied else 0.0), properties=props),
                ]
            )

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    proc = subprocess.run(
        [str(BIN), "noise", "long.tdms", "--channel", "rig/mic", "--trigger-channel", "rig/pressure",
         "--trigger-above", "4", "--format", "json"],
        cwd=tmp_path, capture_output=True, text=True, timeout=600, preexec_fn=limit,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-2000:]
    apps = json.loads(proc.stdout)["applications"]
    assert len(apps) == 12 and [a["squeal"] for a in apps] == [i % 2 == 0 for i in range(12)]
    level = 20 * math.log10(0.2 / 20e-6) + float(a_weighting_db(4000.0))
    assert all(a["peak_level_dBA"] == pytest.approx(level, abs=0.1) for a in apps if a["squeal"])
