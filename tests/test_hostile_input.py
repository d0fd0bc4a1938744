"""Hostile and extreme input, tried as a user would: through the real command line and the real snakemake.

Every case runs in a child process limited to 2 GB of address space and 30 s. Each must be refused with exit
status 2 (the command line) or stop before any job (snakemake), with a message naming the option, key or file,
no traceback, and nothing written.
"""

import csv
import io
import json
import math
import os
import resource
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.io import wavfile

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
LIMIT_BYTES = 2 * 2**30
MODE = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling", "3e7"]


def limited():
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_BYTES, LIMIT_BYTES))


def run(command, cwd):
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=30, preexec_fn=limited)


# --- files a user might hand over -------------------------------------------------------------------------------


def burst(n=25600):
    t = np.arange(n) / 25600.0
    return t, np.exp(-((t - 0.5) ** 2) / 0.02) * np.sin(2 * np.pi * 1700 * t)


def make_files(d: Path) -> None:
    t, x = burst()
    (d / "empty.csv").write_text("")
    (d / "text.csv").write_text("t_s,v\n0,a\n0.001,b\n")
    (d / "uneven.csv").write_text("t_s,v\n0,1\n0.001,2\n0.003,1\n")
    (d / "nan.csv").write_text("t_s,v\n0,1\n0.001,nan\n0.002,1\n")
    lines = ["time,v"] + [f"{1000 * float(a)!r},{float(b)!r}" for a, b in zip(t, x)]
    (d / "in_ms.csv").write_text("\n".join(lines) + "\n")
    np.save(d / "zero.npy", np.zeros(25600))
    np.save(d / "complex.npy", x.astype(complex))
    np.save(d / "matrix.npy", np.zeros((100, 2)))
    np.save(d / "objects.npy", np.array([1, "a"], dtype=object), allow_pickle=True)
    np.save(d / "text.npy", np.array(["a", "b"] * 100))
    wavfile.write(d / "good.wav", 25600, (x * 30000).astype(np.int16))
    raw = (d / "good.wav").read_bytes()
    (d / "truncated.wav").write_bytes(raw[: len(raw) // 2])
    (d / "not.wav").write_bytes(b"RIFF1234WAVEjunkjunk")
    wavfile.write(d / "stereo.wav", 25600, np.stack([x, x], axis=1).astype(np.float32))
    np.save(d / "short.npy", x[:100])
    header = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
    (d / "dup.tsv").write_text(header + "a\t1500\t0.005\t3e7\na\t1600\t0.005\t3e7\n")
    (d / "comma.tsv").write_text(header.replace("\t", ",") + "a,1500,0.005,3e7\n")
    (d / "neg.tsv").write_text(header + "a\t1500\t-0.005\t3e7\n")
    (d / "zero_f.tsv").write_text(header + "a\t0\t0.005\t3e7\n")
    (d / "empty.tsv").write_text("")
    (d / "header_only.tsv").write_text(header)
    (d / "words.tsv").write_text(header + "a\tfifteen hundred\t0.005\t3e7\n")
    (d / "missing.tsv").write_text("mode\tnatural_frequency_hz\tdamping_ratio\na\t1500\t0.005\n")
    (d / "huge.tsv").write_text(header + "a\t1e308\t0.005\t3e7\n")
    (d / "ragged.tsv").write_text(header + "a\t1500\t0.005\n")
    (d / "latin1.tsv").write_bytes((header + "a\t1500\t0.005\t3e7\n").replace("mode", "M\xf6de").encode("latin-1"))
    with open(d / "huge.npy", "wb") as handle:  # a header that declares 8 TB over a few bytes
        np.lib.format.write_array_header_1_0(handle, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)})
        handle.write(bytes(64))
    np.save(d / "cut.npy", x)
    os.mkfifo(d / "fifo.yaml")  # snakemake --configfile waits on it for ever
    (d / "n42.yaml").write_text("42\n")
    (d / "tilde.yaml").write_text("~\n")
    (d / "long_key.yaml").write_text("a" * 1_000_000 + ": 1\n")
    (d / "cut.npy").write_bytes((d / "cut.npy").read_bytes()[:100_000])
    (d / "inf.csv").write_text("t_s,v\n0,1\n0.001,inf\n0.002,1\n")
    t6 = np.arange(154) / 25600.0  # 6 ms: two frames of a 5 ms window
    wavfile.write(d / "six_ms.wav", 25600, (np.sin(2 * np.pi * 1700 * t6) * 30000).astype(np.int16))
    (d / "dup.yaml").write_text("mode:\n  natural_frequency_hz: 1800.0\nmode:\n  damping_ratio: 0.01\n")
    (d / "loop.csv").symlink_to("loop.csv")
    (d / "octal.yaml").write_text("mode:\n  natural_frequency_hz: 01500\n")
    (d / "backwards.csv").write_text("t_s,v\n0,1\n0.002,2\n0.001,1\n")
    (d / "twice.csv").write_text("t_s,v,v\n0,1,1\n0.001,2,2\n")
    (d / "latin1.csv").write_bytes("t_s,Beschleunigung_m_s\xb2\n0,1\n0.001,2\n".encode("latin-1"))
    pd.DataFrame({"t_s": t, "a_m_s2": x}).to_parquet(d / "run.parquet")
    import soundfile
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    with TdmsWriter(str(d / "rig.tdms")) as writer:
        props = {"wf_increment": 1 / 25600}
        writer.write_segment([GroupObject("Rig"), ChannelObject("Rig", "Pad", x, properties=props)])
    (d / "cut.tdms").write_bytes((d / "rig.tdms").read_bytes()[:60_000])
    (d / "junk.mf4").write_bytes(b"MDF     4.10    " + bytes(300))
    soundfile.write(str(d / "mic.flac"), np.stack([x, x], axis=1) * 0.5, 25600, subtype="PCM_24")
    (d / "cut.flac").write_bytes((d / "mic.flac").read_bytes()[: (d / "mic.flac").stat().st_size // 2])
    (d / "text.uff").write_text("    -1\n    58\nnot a data set\n    -1\n")
    (d / "semicolons.csv").write_text("t_s;v\n0;1,5\n0,001;2,5\n")
    (d / "control.tsv").write_text(header.rstrip("\n") + "\tlabel\na\t1500\t0.005\t3e7\tdisc\x00\x1b[31m\n")
    pd.DataFrame({"t_s": t, "note": ["a"] * len(t)}).to_parquet(d / "words.parquet")


CLI_CASES = [
    # stability
    (["stability", *MODE, "--tau-max", "1e6"], "--tau-max-s"),
    (["stability", *MODE, "--tau-max", "1e308"], "--tau-max-s"),
    (["stability", *MODE, "--tau-max", "-1"], "--tau-max-s"),
    (["stability", *MODE, "--tau-max", "nan"], "--tau-max-s"),
    (["stability", *MODE, "--tau-max", "inf"], "--tau-max-s"),
    (["stability", *MODE, "--tau-max", "0"], "--tau-max-s"),
    (["stability", *MODE[:1], "1e308", *MODE[2:], "--tau-max", "0.001"], "--natural-frequency-hz"),
    (["stability", *MODE[:1], "0", *MODE[2:], "--tau-max", "0.001"], "--natural-frequency-hz"),
    (["stability", *MODE[:1], "-5", *MODE[2:], "--tau-max", "0.001"], "--natural-frequency-hz"),
    (["stability", *MODE[:1], "inf", *MODE[2:], "--tau-max", "0.001"], "--natural-frequency-hz"),
    (["stability", *MODE[:1], "", *MODE[2:], "--tau-max", "0.001"], "--natural-frequency-hz"),
    (["stability", *MODE[:3], "-0.1", *MODE[4:], "--tau-max", "0.001"], "--damping-ratio"),
    (["stability", *MODE[:3], "11", *MODE[4:], "--tau-max", "0.001"], "--damping-ratio"),
    (["stability", *MODE[:3], "1e308", *MODE[4:], "--tau-max", "0.001"], "--damping-ratio"),
    (["stability", *MODE[:5], "1e308", "--tau-max", "0.001"], "--coupling-per-s2"),
    (["stability", *MODE[:5], "nan", "--tau-max", "0.001"], "--coupling-per-s2"),
    (["stability", *MODE[:5], "3e7x", "--tau-max", "0.001"], "--coupling-per-s2"),
    (["stability", *MODE, "--tau-max", "0.001", "--format", "xml"], "--format"),
    # roots
    (["roots", *MODE, "--delay", "1e308"], "--delay-s"),
    (["roots", *MODE, "--delay", "1e-320"], "--delay-s"),
    (["roots", *MODE, "--delay", "-1"], "--delay-s"),
    (["roots", *MODE, "--delay", "10"], "--delay-s"),
    (["roots", *MODE, "--delay", "0.0003", "--count", "0"], "--count"),
    (["roots", *MODE, "--delay", "0.0003", "--count", "1e9"], "--count"),
    (["roots", *MODE, "--delay", "0.0003", "--count", "100000000"], "--count"),
    (["roots", *MODE, "--delay", "0.0003", "--count", "300"], "--count"),
    (["roots", *MODE, "--delay", "0.2"], "--delay-s"),
    # simulate
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "1999", "--out", "{d}/o.csv"], "--duration-s"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "1e308", "--out", "{d}/o.csv"], "--duration-s"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--dt", "1e-320", "--out", "{d}/o.csv"], "--dt-s"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--dt", "0.01", "--out", "{d}/o.csv"], "--dt-s"),
    (
        ["simulate", "--natural-frequency-hz", "1e5", *MODE[2:], "--delay", "0.0003", "--duration", "0.05"]
        + ["--out", "{d}/o.csv"],
        "--dt",
    ),
    (["simulate", *MODE, "--delay", "1e-6", "--duration", "0.05", "--out", "{d}/o.csv"], "--delay-s"),
    (
        ["simulate", *MODE, "--delay-schedule", "0:0.0003,0.1", "--duration", "0.05", "--out", "{d}/o.csv"],
        "--delay-schedule",
    ),
    (["simulate", *MODE, "--delay-schedule", "a:b", "--duration", "0.05", "--out", "{d}/o.csv"], "--delay-schedule"),
    (["simulate", *MODE, "--delay-schedule", "0:-1", "--duration", "0.05", "--out", "{d}/o.csv"], "--delay-schedule"),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--impulse-width", "4e-6", "--out", "{d}/o.csv"],
        "--impulse-width",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--impulse-start", "1", "--out", "{d}/o.csv"],
        "--impulse-start",
    ),
    (
        [
            "simulate",
            *MODE,
            "--delay",
            "0.0003",
            "--duration",
            "0.05",
            "--impulse-amplitude",
            "inf",
            "--out",
            "{d}/o.csv",
        ],
        "--impulse-amplitude",
    ),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "{d}"], "--out"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "/proc/o.csv"], "--out"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "{d}/o.txt"], "--out"),
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "{d}/no/such/o.csv"], "--out"),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--normal-force", "50", "--out", "{d}/o.csv"],
        "--normal-force",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--contact-separation", "--out", "{d}/o.csv"],
        "--normal-force",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--contact-separation", "--normal-force", "50"]
        + ["--friction-coefficient", "-1", "--out", "{d}/o.csv"],
        "--friction-coefficient",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--contact-separation", "--normal-force", "50"]
        + ["--modal-mass", "0", "--out", "{d}/o.csv"],
        "--modal-mass",
    ),
    (
        [
            "simulate",
            *MODE,
            "--delay",
            "0.0003",
            "--duration",
            "0.05",
            "--contact-separation",
            "--normal-force",
            "1e308",
        ]
        + ["--out", "{d}/o.csv"],
        "--normal-force",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--contact-separation", "--normal-force", "50"]
        + ["--modal-mass", "1e-300", "--out", "{d}/o.csv"],
        "--modal-mass",
    ),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--impulse-width", "1e308"]
        + ["--out", "{d}/o.csv"],
        "--impulse-width",
    ),
    # tf-metrics
    (["tf-metrics", "{d}/nowhere.csv"], "nowhere.csv"),
    (["tf-metrics", "{d}/empty.csv"], "empty.csv"),
    (["tf-metrics", "{d}/text.csv"], "text.csv"),
    (["tf-metrics", "{d}/uneven.csv"], "uneven.csv"),
    (["tf-metrics", "{d}/nan.csv"], "nan.csv"),
    (["tf-metrics", "{d}/in_ms.csv"], "in ms"),
    (["tf-metrics", "{d}/zero.npy", "--sampling-rate-hz", "25600"], "zero.npy"),
    (["tf-metrics", "{d}/complex.npy", "--sampling-rate-hz", "25600"], "complex.npy"),
    (["tf-metrics", "{d}/matrix.npy", "--sampling-rate-hz", "25600"], "matrix.npy"),
    (["tf-metrics", "{d}/objects.npy", "--sampling-rate-hz", "25600"], "objects.npy"),
    (["tf-metrics", "{d}/text.npy", "--sampling-rate-hz", "25600"], "text.npy"),
    (["tf-metrics", "{d}/short.npy", "--sampling-rate-hz", "25600"], "short.npy"),
    (["tf-metrics", "{d}/zero.npy"], "zero.npy"),
    (["tf-metrics", "{d}/truncated.wav"], "truncated"),
    (["tf-metrics", "{d}/not.wav"], "not.wav"),
    (["tf-metrics", "{d}/stereo.wav", "--column", "5"], "no channel 5"),
    (["tf-metrics", "{d}/good.wav", "--window-s", "100"], "shorter than one analysis window"),
    (["tf-metrics", "{d}/good.wav", "--window-s", "1e-9"], "window"),
    (["tf-metrics", "{d}/good.wav", "--sampling-rate-hz", "-1"], "--sampling-rate-hz"),
    (["tf-metrics", "{d}/huge.npy", "--sampling-rate-hz", "25600"], "1e+12 samples"),
    (["tf-metrics", "{d}/cut.npy", "--sampling-rate-hz", "25600"], "cut.npy: the file is truncated"),
    (["tf-metrics", "{d}/inf.csv"], "inf.csv: 1 value(s) in column 'v' are NaN or infinite"),
    (["tf-metrics", "{d}/backwards.csv"], "'t_s' does not increase at row 3"),
    (["tf-metrics", "{d}/twice.csv"], "'v' appears twice"),
    (["tf-metrics", "{d}/run.parquet", "--column", "t_s"], "'t_s' is the time column"),
    (["tf-metrics", "{d}/words.parquet"], "column 'note' holds text"),
    (["tf-metrics", "/dev/null"], "/dev/null: not a regular file"),
    (["tf-metrics", "{d}/rig.tdms", "--channel", "Accel"], "no channel 'Accel'; the channels are 'Pad'"),
    (["tf-metrics", "{d}/cut.tdms"], "cut.tdms: the TDMS file is truncated"),
    (["tf-metrics", "{d}/junk.mf4"], "junk.mf4: not a readable MDF file"),
    (["tf-metrics", "{d}/cut.flac"], "cut.flac: the sound data cannot be decoded to its end"),
    (["tf-metrics", "{d}/mic.flac", "--channel", "3"], "no channel 3; the file has 2"),
    (["tf-metrics", "{d}/mic.flac", "--sampling-rate-hz", "48000"], "disagrees with the file's 25600 Hz"),
    (["tf-metrics", "{d}/text.uff"], "text.uff"),
    (["tf-metrics", "{d}/good.wav", "--threshold", "0"], "--threshold"),
    (["tf-metrics", "{d}/good.wav", "--threshold", "nan"], "--threshold"),
    (["tf-metrics", "/dev/zero", "--sampling-rate-hz", "1"], "/dev/zero: not a regular file"),
    (["tf-metrics", "{d}"], "is a folder"),
    (["tf-metrics", "{d}/semicolons.csv"], "semicolons.csv (v): 0.002 s long"),
    (
        ["tf-metrics", "{d}/good.wav", "--column", "accel"],
        "argument --channel: {d}/good.wav: channels of a sound file are numbered from 1",
    ),
    (["tf-metrics", "{d}/good.wav", "--channel", "2"], "no channel 2; the file has 1"),
    (["tf-metrics", "{d}/good.wav", "--channel", "0"], "no channel 0; the file has 1 (numbered from 1)"),
    (["tf-metrics", "{d}/run.parquet", "--channel", "v_m_s"], "no column 'v_m_s'; the columns are 't_s', 'a_m_s2'"),
    (["tf-metrics", "{d}/run.parquet", "--sampling-rate-hz", "1000"], "argument --sampling-rate-hz"),
    (["tf-metrics", "{d}/good.wav", "--time-unit", "h"], "--time-unit"),
    (["tf-metrics", "{d}/good.wav", "--window-s", "1e308"], "--window-s"),
    (["tf-metrics", "{d}/good.wav", "--window-s", "0.0001"], "argument --window-s: for"),
    (["tf-metrics", ""], "the signal path is empty"),
    # orbit, orbit-branch
    (["orbit", *MODE, "--delay", "0.0003"], "argument --contact-separation: is required"),
    (["orbit", *MODE, "--delay", "0.0003", "--contact-separation"], "argument --normal-force-N: is required"),
    (["orbit", *MODE, "--delay", "0.5", "--contact-separation", "--normal-force", "50"], "--delay-s: a delay of 0.5 s"),
    (["orbit", *MODE, "--delay", "-1", "--contact-separation", "--normal-force", "50"], "--delay-s"),
    (["orbit", *MODE, "--delay", "nan", "--contact-separation", "--normal-force", "50"], "--delay-s"),
    (["orbit", *MODE, "--delay", "0.0003", "--contact-separation", "--normal-force", "0"], "--normal-force-N"),
    (
        [
            "orbit",
            *MODE,
            "--delay",
            "0.0003",
            "--contact-separation",
            "--normal-force",
            "50",
            "--waveform",
            "{d}/w.txt",
        ],
        "--waveform",
    ),
    (
        [
            "orbit",
            *MODE,
            "--delay",
            "0.00029",
            "--contact-separation",
            "--normal-force",
            "50",
            "--waveform",
            "{d}/w.csv",
        ],
        "argument --waveform: no orbit to write",
    ),
    (
        [
            "orbit",
            "--natural-frequency-hz",
            "1e5",
            *MODE[2:],
            "--delay",
            "0.0003",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "spans 30 periods",
    ),
    (["orbit-branch", *MODE, "--contact-separation", "--normal-force", "50"], "argument --delay-from-s: is required"),
    (
        [
            "orbit-branch",
            *MODE,
            "--delay-from",
            "0.0004",
            "--delay-to",
            "0.0003",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --delay-to-s: must be > --delay-from-s",
    ),
    (
        ["orbit-branch", *MODE, "--delay-from", "0.0003", "--contact-separation", "--normal-force", "50"],
        "argument --delay-to-s: is required",
    ),
    (  # one ulp wide: no continuation step fell inside, and only comments were printed
        ["orbit-branch", *MODE, "--delay-from", "0.0003", "--delay-to", "0.00030000000000000003"]
        + ["--contact-separation", "--normal-force", "50"],
        "argument --delay-to-s: the range 0.0003 .. 0.00030000000000000003 s is narrower than 1e-9",
    ),
    (  # 5000 points ran 61 s with nothing on a pipe for 30 s
        ["orbit-branch", *MODE, "--delay-from", "0.0003", "--delay-to", "0.0004", "--points", "5000"]
        + ["--contact-separation", "--normal-force", "50"],
        "argument --points: must be a whole number 2..1000",
    ),
    (
        [
            "orbit-branch",
            *MODE,
            "--delay-from",
            "0.0003",
            "--delay-to",
            "0.0004",
            "--coupling-from",
            "1e6",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --coupling-from-per-s2: give either",
    ),
    (
        [
            "orbit-branch",
            *MODE,
            "--coupling-from",
            "1e6",
            "--coupling-to",
            "1e8",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --delay-s: is required",
    ),
    (
        [
            "orbit-branch",
            *MODE,
            "--delay-from",
            "0.0003",
            "--delay-to",
            "0.0004",
            "--points",
            "1",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "--points",
    ),
    (
        [
            "orbit-branch",
            *MODE,
            "--delay-from",
            "0.0003",
            "--delay-to",
            "1",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --delay-to-s: a delay of",
    ),
    (["orbit-branch", *MODE, "--delay-from", "0.0003", "--delay-to", "0.0004"], "--contact-separation"),
    (
        ["orbit", *MODE[:4], "--coupling", "1e14", "--delay", "0.0003", "--contact-separation", "--normal-force", "50"],
        "argument --coupling-per-s2: |k_n| = 1e+14",
    ),
    (
        [
            "orbit",
            *MODE[:4],
            "--coupling",
            "-1e14",
            "--delay",
            "0.0003",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --coupling-per-s2: |k_n| = 1e+14",
    ),
    (
        [
            "orbit-branch",
            *MODE,
            "--delay",
            "0.0003",
            "--coupling-from",
            "1e9",
            "--coupling-to",
            "1e10",
            "--contact-separation",
            "--normal-force",
            "50",
        ],
        "argument --coupling-from-per-s2: the range of k_n",
    ),
    # second round: silent wrong answers
    (
        ["stability", *MODE[:4], "--coupling", "0", "--natural-frequency-hz", "1e-200", "--tau-max-s", "0.01"],
        "--natural-frequency-hz",
    ),
    (["tf-metrics", "{d}/six_ms.wav", "--window-s", "0.005"], "shorter than one analysis window"),
    (
        ["sweep", "--configfile", "{d}/dup.yaml", "--results-dir", "out"],
        "config key 'mode' is given twice, on lines 1 and 3",
    ),
    (
        ["sweep", "--configfile", "{d}/octal.yaml", "--results-dir", "out"],
        "'mode.natural_frequency_hz' = 01500 (line 2)",
    ),
    # second round: odd paths
    (["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "{d}/loop.csv"], "symlink loop"),
    (
        ["simulate", *MODE, "--delay", "0.0003", "--duration", "0.05", "--out", "{d}/good.wav/o.csv"],
        "is a file, not a folder",
    ),
    (["tf-metrics", "{d}/loop.csv"], "loop.csv: a symlink loop"),
    (["propensity", "{d}/loop.csv"], "symlink loop"),
    # second round: messages cut to a readable length
    (["stability", *MODE, "--tau-max-s", "1" * 100_001], "characters)..."),
    (["tf-metrics", "{d}/good.wav", "--channel", "x" * 100_000], "characters)..."),
    # propensity
    (["propensity", "{d}/nowhere.tsv"], "nowhere.tsv"),
    (["propensity", "{d}/dup.tsv"], "row 2"),
    (["propensity", "{d}/comma.tsv"], "tab-separated"),
    (["propensity", "{d}/neg.tsv"], "'damping_ratio'"),
    (["propensity", "{d}/zero_f.tsv"], "'natural_frequency_hz'"),
    (["propensity", "{d}/empty.tsv"], "empty"),
    (["propensity", "{d}/header_only.tsv"], "no mode"),
    (["propensity", "{d}/words.tsv"], "text where a number belongs"),
    (["propensity", "{d}/missing.tsv"], "'coupling_per_s2'"),
    (["propensity", "{d}/huge.tsv"], "'natural_frequency_hz'"),
    (["propensity", "{d}/ragged.tsv"], "row 1"),
    (["propensity", "{d}/latin1.tsv"], "latin1.tsv: not UTF-8 text (line 1"),
    (["propensity", "{d}"], "is a folder"),
    (["propensity", "/dev/null"], "not a regular file"),
    (["propensity", "{d}/control.tsv"], "column 'label'"),
    # check-config: the files snakemake --configfile reads before the workflow's own checks
    (["check-config", "{d}/fifo.yaml"], "argument FILE: {d}/fifo.yaml: not a regular file"),
    (["check-config", "/dev/zero"], "argument FILE: /dev/zero: not a regular file"),
    (["check-config", "{d}/n42.yaml"], "argument FILE: {d}/n42.yaml: a config file holds a mapping"),
    (["check-config", "{d}/tilde.yaml"], "argument FILE: {d}/tilde.yaml: a config file holds a mapping"),
    (["check-config", "{d}/long_key.yaml"], "argument FILE: {d}/long_key.yaml: "),
    (["check-config", "{d}/latin1.tsv"], "argument FILE: {d}/latin1.tsv: "),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("hostile")
    make_files(d)
    return d


@pytest.fixture(scope="module")
def cli_results(files, tmp_path_factory):
    """Every command-line case, all in one process under the cases' memory limit (tests/cli_runs.py: the command's
    own main), each in its own empty working folder."""
    before = sorted(p.name for p in files.iterdir())
    folders = [tmp_path_factory.mktemp(f"cli{index}") for index in range(len(CLI_CASES))]
    jobs = [[[a.replace("{d}", str(files)) for a in args], str(cwd)] for (args, _), cwd in zip(CLI_CASES, folders)]
    proc = subprocess.run([sys.executable, str(Path(__file__).parent / "cli_runs.py")], input=json.dumps(jobs),
                          capture_output=True, text=True, timeout=900, preexec_fn=limited)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = [(r, sorted(p.name for p in cwd.iterdir())) for r, cwd in zip(json.loads(proc.stdout), folders)]
    return results, before, sorted(p.name for p in files.iterdir())


def _refused(result, named, files):
    assert result["code"] == 2, (result["code"], result["stdout"][-500:], result["stderr"][-1500:])
    assert named.replace("{d}", str(files)) in result["stderr"], result["stderr"][-1500:]
    assert "Traceback" not in result["stderr"] and result["stdout"] == ""
    assert len(result["stderr"]) < 3000  # the usage lines and one readable message, never an echo of a huge value


@pytest.mark.parametrize("index", range(len(CLI_CASES)), ids=[f"{a[0]}-{i}" for i, (a, _) in enumerate(CLI_CASES)])
def test_the_command_line_refuses_by_name(cli_results, files, index):
    results, before, after = cli_results
    result, left_in_cwd = results[index]
    _refused(result, CLI_CASES[index][1], files)
    assert left_in_cwd == []
    assert after == before  # nothing written beside the inputs, no temporary left


@pytest.mark.parametrize("index", [0, len(CLI_CASES) // 2, len(CLI_CASES) - 1])
def test_the_real_command_exits_2_naming_the_mistake(files, tmp_path, index):
    """Three of the cases through the squeal-delay process itself: its exit status and what it prints."""
    args, named = CLI_CASES[index]
    proc = run([str(BIN / "squeal-delay"), *(a.replace("{d}", str(files)) for a in args)], tmp_path)
    _refused({"code": proc.returncode, "stdout": proc.stdout, "stderr": proc.stderr}, named, files)
    assert list(tmp_path.iterdir()) == []


def test_an_8_bit_wav_is_read_around_its_offset(files, tmp_path):
    _, x = burst()
    wavfile.write(tmp_path / "u8.wav", 25600, np.round(x * 100 + 128).astype(np.uint8))
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", str(tmp_path / "u8.wav"), "--format", "json"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert '"f_bounded_hz": 1700.0' in proc.stdout  # the burst's 1700 Hz (the offset would leave nothing)


def test_a_signal_scaled_by_1e305_gives_the_same_frequencies(files, tmp_path):
    _, x = burst()
    metrics = []
    for scale in (1.0, 1e305, 1e-305):
        np.save(tmp_path / "s.npy", x * scale)
        proc = run(
            [str(BIN / "squeal-delay"), "tf-metrics", str(tmp_path / "s.npy"), "--sampling-rate-hz", "25600"]
            + ["--format", "json"],
            tmp_path,
        )
        assert proc.returncode == 0, proc.stderr
        metrics.append(json.loads(proc.stdout))
    for scaled in metrics[1:]:  # every metric is scale-free; x * 1e305 itself rounds each sample, hence 1e-9
        for key, value in metrics[0].items():
            if isinstance(value, float):
                assert scaled[key] == pytest.approx(value, rel=1e-9), key


# --- the workflow ------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("workflow")
    for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, d / name)
    t, x = burst()
    (d / "zero.csv").write_text("t_s,v\n" + "".join(f"{float(a)!r},0.0\n" for a in t))
    (d / "in_ms.csv").write_text("time,v\n" + "".join(f"{1000 * float(a)!r},{float(b)!r}\n" for a, b in zip(t, x)))
    levels = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    levels += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 10)]
    (d / "laughs.yaml").write_text("\n".join(levels) + "\nreport: {title: *a9}\n")
    (d / "nan.yaml").write_text("stability: {tau_max_s: .nan}\n")
    (d / "tag.yaml").write_text("report: {title: !!python/name:os.system}\n")
    (d / "long_text.yaml").write_text(
        "a: &a '" + "x" * 199 + "'\nreport: {title: *a}\nb: [" + ", ".join(["*a"] * 600) + "]\n"
    )
    (d / "dup.yaml").write_text("mode:\n  natural_frequency_hz: 2.0e+7\nmode:\n  damping_ratio: 0.01\n")
    wavfile.write(d / "tone.wav", 25600, (np.sin(2 * np.pi * 1700 * np.arange(25600) / 25600) * 3e4).astype(np.int16))
    (d / "noise.wav").write_bytes(np.random.default_rng(3).bytes(4096))
    sheet = "recording\tpath\tchannel\n"
    (d / "rec_passwd.tsv").write_text(sheet + "r1\t/etc/passwd\t\n")
    (d / "rec_noise.tsv").write_text(sheet + "r1\tnoise.wav\t\n")
    (d / "rec_pad.tsv").write_text(sheet + "r1\ttone.wav\tPad\n")
    (d / "rec_events.tsv").write_text(sheet + "events.csv\ttone.wav\t1\n")
    (d / "rec_long.tsv").write_text(sheet + "a" * 100 + "\ttone.wav\t1\n")
    noise = "recording\tpath\tchannel\tquantity\ttrigger_channel\ttrigger_above\n"
    (d / "rec_trigger.tsv").write_text(noise + "r1\ttone.wav\t1\tsound_pressure\t3\t1\n")
    (d / "rec_rig.tsv").write_text("recording\tpath\trig\nr1\ttone.wav\tcorner\n")
    (d / "rec_level.tsv").write_text(noise.replace("\ttrigger_above", "") + "r1\ttone.wav\t1\tsound_pressure\t1\n")
    mode_header = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
    (d / "modes_propensity.tsv").write_text(mode_header + "propensity.csv\t1500\t0.005\t3e7\n")
    (d / "modes_zeros.tsv").write_text(mode_header + "m" + "0" * 20 + "\t1500\t0.005\t3e7\n")
    (d / "octal.yaml").write_text("mode:\n  natural_frequency_hz: 0700\n")
    models = "model\tfile\ttau_max_s\tfriction_from\tfriction_to\tcea_delays_s\n"
    ok = "config/coupled/hoffmann_2dof.yaml"
    (d / "models_missing.tsv").write_text(models + "m1\tnowhere.yaml\t0.001\t0\t0.5\t\n")
    (d / "models_no_friction.tsv").write_text(models + "m1\tdelayed.yaml\t0.001\t0\t0.5\t\n")
    (d / "delayed.yaml").write_text(
        "mass_kg: 1\ndamping_N_s_per_m: 1\nstiffness_N_per_m: 1e6\ndelayed_stiffness_N_per_m: 1e5\n"
    )
    (d / "models_range.tsv").write_text(models + f"m1\t{ok}\t0.001\t0.5\t0.5\t\n")
    (d / "models_delays.tsv").write_text(models + f"m1\t{ok}\t0.001\t0\t0.5\t1e-4, 5e\n")
    (d / "models_clash.tsv").write_text(models + f"models.csv\t{ok}\t0.001\t0\t0.5\t\n")
    (d / "singular.yaml").write_text(
        "mass_kg: [[1, 2], [2, 4]]\ndamping_N_s_per_m: [[0, 0], [0, 0]]\nstiffness_N_per_m: [[1, 0], [0, 1]]\n"
        "friction: {coupling_N_per_m: [[0, 1], [0, 0]], coefficient: 0.3}\n"
    )
    (d / "models_singular.tsv").write_text(models + "m1\tsingular.yaml\t0.001\t0\t0.5\t\n")
    runs = models.replace("\n", "\trun_delay_s\trun_pulse_dof\n")
    (d / "models_pulse.tsv").write_text(runs + f"m1\t{ok}\t0.001\t0\t0.5\t\t1e-4\twheel\n")
    (d / "models_run_delay.tsv").write_text(runs + f"m1\t{ok}\t0.001\t0\t0.5\t\t1e-6\t\n")
    (d / "models_pulse_alone.tsv").write_text(runs + f"m1\t{ok}\t0.001\t0\t0.5\t\t\tnormal\n")
    (d / "models_orbit_delay.tsv").write_text(models + f"m1\t{ok}\t0.05\t0\t0.5\t\n")
    header = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
    (d / "many_modes.tsv").write_text(header + "".join(f"m{i}\t{1000 + i}\t0.005\t3e7\n" for i in range(201)))
    return d


CONFIG_CASES = [
    (["--config", "orbits={delay_from_s: 0.001, delay_to_s: 0.0005}"], "'orbits'"),
    (["--config", "orbits={delay_to_s: 0.05}"], "orbits.delay_to_s"),
    (["--config", "orbits={check_dt_s: 1.0e-9, check_duration_s: 60}"], "orbits.check_duration_s"),
    (["--config", "orbits={coupling_from: 1.0e+8, coupling_to: 1.0e+6}"], "'orbits'"),
    (["--config", "mode={natural_frequency_hz: 1.0e+6}"], "simulation.dt_s"),
    (["--config", "charts={tau_points: 20000, parameter_points: 20000}"], "'charts'"),
    (["--config", "modes={chart_tau_points: 20000, chart_coupling_points: 20000}"], "'modes'"),
    (["--config", "maps={points: 5000, tau_points: 5000}"], "'maps'"),
    (["--config", "timefreq={hop_s: 1.0e-9}"], "timefreq.hop_s"),
    (["--config", "timefreq={hop_s: 0.5}"], "timefreq.hop_s"),
    (["--configfile", "laughs.yaml"], "YAML aliases"),
    (["--configfile", "nan.yaml"], "stability.tau_max_s"),
    (["--config", "maps={start: 2.0e+8, stop: 1.0e+6}"], "'maps'"),
    (["--config", "maps={tau_min_s: 0.002}"], "'maps'"),
    (["--config", "maps={tau_min_s: 1.0e-6}"], "maps.tau_min_s"),
    (["--config", "maps={shards: 0}"], "maps.shards"),
    (["--config", "simulation={contact: {delay_s: 1.0e-6}}"], "simulation.contact.delay_s"),
    (["--config", "simulation={linear: {stable_delays_s: [1.0e-6]}}"], "simulation.linear.stable_delays_s"),
    (["--config", "disappearance={ramp_rate_s_per_s: 0}"], "'disappearance'"),
    (["--config", "disappearance={ramp_rate_s_per_s: 1.0e-4}"], "'disappearance'"),
    (["--config", "disappearance={rising: {ramp_rate_s_per_s: -1.0e-4}}"], "disappearance.rising"),
    (["--config", "simulation={preload: {settle_s: 1.0}}"], "simulation.preload"),
    (["--config", "disappearance={bounded_window_s: [0.2, 0.15]}"], "disappearance.bounded_window_s"),
    (["--config", "simulation={linear: {fit_window_s: 0.5}}"], "simulation.linear.fit_window_s"),
    (["--config", "simulation={preload: {points: 10000}}"], "simulation.preload.duration_s"),
    (["--config", "simulation={excitation: {width_s: 1.0e-7}}"], "simulation.excitation.width_s"),
    (["--config", "timefreq={signal: {path: zero.csv, column: v}}"], "zero.csv"),
    (["--config", "timefreq={signal: {path: in_ms.csv, column: v}}"], "in ms"),
    (["--config", "mode_sheet=nowhere.tsv"], "nowhere.tsv"),
    (["--config", "mode={damping_ratio: -1}"], "mode.damping_ratio"),
    (["--config", "stability={scan_points: 2.5}"], "stability.scan_points"),
    (["--config", "maps={shards: 100000}"], "maps.shards"),
    (["--config", "maps={shards: 200, points: 10, tau_points: 10}"], "maps.shards"),
    (["--config", "simulation={dt_s: 1.0e-9}"], "simulation.dt_s = 1e-09"),
    (["--config", "simulation={contact: {normal_force_N: 1.0e+308}}"], "simulation.contact.normal_force_N"),
    (["--config", "mode_sheet=many_modes.tsv"], "201 modes"),
    (["--config", "timefreq={signal: {label: " + "x" * 201 + "}}"], "timefreq.signal.label"),
    (["--config", "timefreq={signal: {path: /dev/null}}"], "/dev/null: not a regular file"),
    (["--config", "timefreq={signal: {path: data}}"], "data: is a folder"),
    (["--config", "mode_sheet=config"], "config: is a folder"),
    (["--configfile", "long_text.yaml"], "characters of text"),
    (["--config", "campaign={sheet: nowhere.tsv}"], "campaign.sheet: nowhere.tsv: file not found"),
    (["--config", "campaign={threshold: -1}"], "campaign.threshold"),
    (["--config", "campaign={mem_mb_per_job: 10}"], "campaign.mem_mb_per_job"),
    # second round: silent wrong answers
    (["--configfile", "dup.yaml"], "config key 'mode' is given twice, on lines 1 and 3"),
    (["--configfile", "octal.yaml"], "config key 'mode.natural_frequency_hz' = 0700 (line 2) has a leading zero"),
    (["--config", "mode={natural_frequency_hz: 1.0e-200}"], "mode.natural_frequency_hz"),
    (["--config", "sweeps={natural_frequency: {start: 1.0e-200, stop: 3000.0}}"], "sweeps.natural_frequency.start"),
    (["--config", "simulation={linear: {stable_delays_s: []}}"], "simulation.linear.stable_delays_s"),
    # second round: start checks that came too late
    (["--config", "campaign={sheet: rec_passwd.tsv}"], "recording 'r1': /etc/passwd: unknown file type"),
    (["--config", "campaign={sheet: rec_noise.tsv}"], "noise.wav: not a readable WAV file"),
    (["--config", "campaign={sheet: rec_pad.tsv}"], "channels of a sound file are numbered from 1"),
    (["--config", "campaign={sheet: rec_events.tsv}"], "'events.csv' ends in .csv"),
    (["--config", "campaign={sheet: rec_long.tsv}"], "repeated 100 times"),
    # a noise test: the sheet's sound-pressure columns and the config's criteria
    (["--config", "campaign={sheet: rec_trigger.tsv}"], "column 'trigger_channel'"),
    (["--config", "campaign={sheet: rec_rig.tsv}"], "column 'rig' is for a record of sound pressure"),
    (["--config", "campaign={sheet: rec_level.tsv}"], "without 'trigger_above'"),
    (["--config", "campaign={noise: {band_hz: [3000, 1000]}}"], "campaign.noise.band_hz"),
    (["--config", "campaign={noise: {match_tolerance_rel: 2}}"], "campaign.noise.match_tolerance_rel"),
    (["--config", "campaign={noise: {speed_bins: [50, 10]}}"], "campaign.noise.speed_bins"),
    (["--config", "campaign={noise: {min_length_s: 0.1}}"], "campaign.noise.min_length_s"),
    (["--config", "mode_sheet=modes_propensity.tsv"], "'propensity.csv' ends in .csv"),
    (["--config", "mode_sheet=modes_zeros.tsv"], "'0' repeated 20 times"),
    # coupled models: the models sheet and every model file it names
    (["--config", "coupled={sheet: nowhere.tsv}"], "coupled.sheet: nowhere.tsv"),
    (["--config", "coupled={sheet: models_missing.tsv}"], "column 'file': nowhere.yaml: no such file"),
    (["--config", "coupled={sheet: models_no_friction.tsv}"], "the pipeline sweeps the friction coefficient"),
    (["--config", "coupled={sheet: models_range.tsv}"], "column 'friction_to': 0.5 must be > friction_from"),
    (["--config", "coupled={sheet: models_delays.tsv}"], "column 'cea_delays_s': '5e' is not a number"),
    (["--config", "coupled={sheet: models_clash.tsv}"], "ends in .csv"),
    (["--config", "coupled={sheet: models_singular.tsv}"], "singular.yaml: mass_kg: the mass matrix is singular"),
    (["--config", "coupled={chart_delay_points: 1}"], "coupled.chart_delay_points"),
    (["--config", "coupled={sheet: models_pulse.tsv}"], "column 'run_pulse_dof': 'wheel' is not a degree of freedom"),
    (["--config", "coupled={sheet: models_run_delay.tsv}"], "coupled.runs.dt_s = 5e-06 for model 'm1'"),
    (["--config", "coupled={sheet: models_pulse_alone.tsv}"], "needs their delay, run_delay_s"),
    (["--config", "coupled={runs: {dt_s: 2.0e-4}}"], "cannot resolve the model"),
    (["--config", "coupled={runs: {linear_duration_s: 0.1}}"], "coupled.runs.linear_duration_s"),
    (["--config", "coupled={maps: {dt_s: 2.0e-4}}"], "coupled.maps for model 'hoffmann_2dof'"),
    (["--config", "coupled={maps: {min_duration_s: 0.05}}"], "coupled.maps.min_duration_s"),
    (["--config", "coupled={orbits: {max_step: 0}}"], "coupled.orbits.max_step"),
    (["--config", "coupled={sheet: models_orbit_delay.tsv}"], "too long for its orbits"),
]


@pytest.fixture(scope="module")
def config_results(workdir):
    """Every config case as a dry run, all in one process (tests/dry_runs.py: the command line's own parser and
    API call; a dry run writes only .snakemake/)."""
    proc = subprocess.run([sys.executable, str(Path(__file__).parent / "dry_runs.py")], cwd=workdir,
                          input=json.dumps([args for args, _ in CONFIG_CASES]), capture_output=True, text=True,
                          timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout)


@pytest.mark.parametrize("index", range(len(CONFIG_CASES)), ids=[f"config-{i}" for i in range(len(CONFIG_CASES))])
def test_the_workflow_refuses_before_any_job(config_results, workdir, index):
    result = config_results[index]
    named = CONFIG_CASES[index][1]
    message = result["text"]
    assert not result["ok"], message[-1500:]
    assert "Invalid configuration" in message and named in message, message[-1500:]
    assert "Traceback" not in message
    assert not (workdir / "results").exists()


@pytest.mark.parametrize("index", [0, len(CONFIG_CASES) - 1])
def test_the_real_command_exits_nonzero_on_a_bad_config(workdir, index):
    """Two of the cases through the snakemake process itself: its exit status and what it prints."""
    args, named = CONFIG_CASES[index]
    proc = run([str(BIN / "snakemake"), "--cores", "1", "-n", "--nolock", *args], workdir)
    message = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Invalid configuration" in message and named in message, message[-1500:]
    assert "Traceback" not in message and not (workdir / "results").exists()


def test_a_time_column_named_in_ms_is_read_in_ms(files, tmp_path):
    (tmp_path / "t_ms.csv").write_text((files / "in_ms.csv").read_text().replace("time,v", "t_ms,v", 1))
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", str(tmp_path / "t_ms.csv"), "--format", "json"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["f_bounded_hz"] == pytest.approx(1700.0, abs=1.0)


def test_a_parquet_table_is_read_by_its_first_value_column(files, tmp_path):
    """A simulation written by the CLI or the pipeline (t_s, then values): no --column needed."""
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", str(files / "run.parquet"), "--format", "json"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["f_bounded_hz"] == pytest.approx(1700.0, abs=1.0)  # the burst's frequency


def test_a_sheet_of_300000_modes_is_ranked_in_bounded_time_and_memory(tmp_path):
    header = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
    rows = "".join(f"m{i}\t{1000 + i % 5000}\t0.005\t3e7\n" for i in range(300_000))
    (tmp_path / "big.tsv").write_text(header + rows)
    proc = run([str(BIN / "squeal-delay"), "propensity", str(tmp_path / "big.tsv")], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    assert "(the 200 first by tau* of 300000" in proc.stdout


def test_a_damping_ratio_at_the_smallest_float_gives_no_warning(tmp_path):
    proc = run([str(BIN / "squeal-delay"), "stability", *MODE[:3], "5e-324", *MODE[4:], "--tau-max", "0.001"], tmp_path)
    assert proc.returncode == 0 and proc.stderr == "", proc.stderr
    # the undamped limit in closed form: omega^2 = omega_n^2 + k_n, exp(-i omega tau) = -1, so tau = pi / omega
    first = next(line.split() for line in proc.stdout.splitlines() if line.strip().startswith("0.000"))
    assert float(first[0]) == pytest.approx(math.pi / math.sqrt((2 * math.pi * 1500) ** 2 + 3e7), rel=1e-9)


def test_a_count_written_as_4_0_is_4(workdir):
    command = [str(BIN / "snakemake"), "--cores", "1", "map_gather", "-n", "--quiet", "rules"]
    proc = run([*command, "--config", "maps={shards: 4.0}"], workdir)
    assert proc.returncode == 0, proc.stderr[-1500:]
    assert ["map_shard", "4"] in [line.split() for line in (proc.stdout + proc.stderr).splitlines()]


def test_a_python_tag_in_a_config_file_is_not_resolved(workdir):
    """Snakemake's own loader refuses !!python/name:os.system (it does not import it); the project loads safely."""
    proc = run([str(BIN / "snakemake"), "--cores", "1", "-n", "--configfile", "tag.yaml"], workdir)
    assert proc.returncode != 0 and "not valid JSON or YAML" in proc.stdout + proc.stderr
    assert not (workdir / "results").exists()


def test_the_catalogue_is_large_enough():
    assert len(CLI_CASES) + len(CONFIG_CASES) >= 60
    assert math.isclose(LIMIT_BYTES, 2**31)


def test_a_response_past_the_floating_point_range_is_cut_not_written_as_nan(tmp_path):
    """k_n = 8e7 at tau = 0.3 ms grows fast: the file holds the finite rows before the overflow, and says so."""
    import pandas as pd

    out = tmp_path / "run.parquet"
    args = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling", "8e7", "--delay", "0.0003"]
    proc = run([str(BIN / "squeal-delay"), "simulate", *args, "--duration", "20", "--out", str(out)], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "grew past the floating-point range at t = " in proc.stdout
    data = pd.read_parquet(out)
    assert np.isfinite(data.to_numpy()).all() and 0 < len(data) < 2_000_001


@pytest.mark.parametrize(
    "rate_hz, duration_s, tone_hz, window_s",
    [(25600, 0.015, 1700.0, 0.005), (1_000_000, 0.012, 20_000.0, 0.001), (1e9, 12e-6, 2e7, 1e-6)],
)
def test_a_short_record_keeps_its_clear_tone(tmp_path, rate_hz, duration_s, tone_hz, window_s):
    """The hop scales with a short window: a clean tone filling a short record is one event at its frequency
    (with the 5 ms hop these gave no event, and at 1 GHz a NaN noise floor)."""
    t = np.arange(int(round(duration_s * rate_hz))) / rate_hz
    x = np.sin(2 * np.pi * tone_hz * t) + 0.01 * np.random.default_rng(7).standard_normal(len(t))
    path = tmp_path / "short.csv"
    pd.DataFrame({"t_s": t, "v": x}).to_csv(path, index=False, float_format="%.17g")  # pandas writes it, not we
    command = ["tf-metrics", str(path), "--window-s", repr(window_s), "--format", "csv"]
    proc = run([str(BIN / "squeal-delay"), *command], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    assert "Warning" not in proc.stderr and "nan" not in proc.stdout.lower(), proc.stderr + proc.stdout
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert len(rows) == 1
    assert float(rows[0]["center_freq_hz"]) == pytest.approx(tone_hz, rel=2e-3)


def test_a_config_file_of_comments_only_is_an_empty_config(files, tmp_path):
    (tmp_path / "comments.yaml").write_text("# nothing set here: the defaults hold\n")
    proc = run([str(BIN / "squeal-delay"), "sweep", "--configfile", "comments.yaml", "--results-dir", "out"], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    assert (tmp_path / "out" / "sweeps" / "min_delay_vs_coupling.csv").is_file()


def test_a_run_that_overflows_at_once_has_a_summary_that_agrees_with_itself(tmp_path):
    """An amplitude of -1e308 overflows in the first step of the pulse: the warning says so (it said "|x| = 0 m,
    past 1 m") and the metadata's largest |x| is infinite, as its grew_past_1_m says."""
    out = tmp_path / "o.csv"
    args = [*MODE, "--delay", "0.0003", "--duration", "0.05", "--impulse-amplitude", "-1e308", "--out", str(out)]
    proc = run([str(BIN / "squeal-delay"), "simulate", *args], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    assert "passes the floating-point range at t = 0.01" in proc.stderr and "|x| = 0 m" not in proc.stderr
    meta = json.loads((tmp_path / "o.csv.json").read_text())
    assert meta["grew_past_1_m"] is True and meta["max_abs_x_m"] == "inf" and meta["overflow_at_s"] > 0.01


def _burst_csv(path, seconds, rate_hz=51200.0, float_format="%.9g"):
    """A clean 1700 Hz tone under noise, as pandas writes a table: time to nine significant digits, so the later
    stamps are coarser than the early ones (1e-6 s from 100 s on, 1e-11 s at the start)."""
    t = np.arange(int(seconds * rate_hz)) / rate_hz
    x = np.sin(2 * np.pi * 1700.0 * t) + 0.01 * np.random.default_rng(0).standard_normal(len(t))
    pd.DataFrame({"t_s": t, "a_m_s2": x}).to_csv(path, index=False, float_format=float_format)
    return path


def test_a_46_mb_csv_of_2_million_rows_is_analysed_in_bounded_memory(tmp_path):
    """39 s at 51.2 kHz: it ran out of memory under 2 GB (the resolution check made a string per row, and the
    spectrogram was refused with advice to use a hop option tf-metrics does not have)."""
    path = _burst_csv(tmp_path / "long.csv", 39.0625)
    assert path.stat().st_size > 40e6
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", str(path), "--format", "csv"], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert len(rows) == 1 and float(rows[0]["center_freq_hz"]) == pytest.approx(1700.0, rel=1e-4)


def test_stamps_written_to_significant_digits_are_judged_each_by_its_own(tmp_path):
    """``%.6g`` writes 256 Hz stamps exact below 1 s, to 1e-4 s from 10 s and to 1e-3 s from 100 s: each is
    within its own rounding, so the table is uniform (the finest resolution of any stamp, applied to all, called
    it uneven); a sample dropped at 150 s is still found."""
    rate = 256.0
    t = np.arange(int(200 * rate)) / rate
    x = np.sin(2 * np.pi * 40.0 * t)
    frame = pd.DataFrame({"t_s": t, "v": x})
    frame.to_csv(tmp_path / "g.csv", index=False, float_format="%.6g")
    from squeal_delay.signals.measured import read_signal

    assert read_signal(tmp_path / "g.csv").sampling_rate_hz == pytest.approx(rate, rel=1e-6)
    frame.drop(index=int(150 * rate)).to_csv(tmp_path / "gap.csv", index=False, float_format="%.6g")
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", "gap.csv"], tmp_path)
    assert proc.returncode == 2 and "unevenly spaced (a step of 0.008 s" in proc.stderr
    assert f"at row {int(150 * rate) + 1}" in proc.stderr and "Traceback" not in proc.stderr


def test_a_39_s_wav_at_51_2_khz_is_analysed(tmp_path):
    """It was refused with "use a hop of at least 0.008 s", an option tf-metrics does not have."""
    t = np.arange(int(39 * 51200)) / 51200.0
    x = 0.5 * np.sin(2 * np.pi * 2300.0 * t) * (t > 10) * (t < 30)
    x += 0.001 * np.random.default_rng(1).standard_normal(len(t))
    wavfile.write(tmp_path / "long.wav", 51200, (x * 32767).astype(np.int16))
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", "long.wav", "--format", "csv"], tmp_path)
    assert proc.returncode == 0, proc.stderr[-1500:]
    rows = list(csv.DictReader(io.StringIO(proc.stdout)))
    assert len(rows) == 1 and float(rows[0]["center_freq_hz"]) == pytest.approx(2300.0, rel=1e-4)
    assert float(rows[0]["start_s"]) == pytest.approx(10.0, abs=0.05)
    assert float(rows[0]["end_s"]) == pytest.approx(30.0, abs=0.05)


def test_a_table_longer_than_the_limit_is_refused_before_it_is_parsed(tmp_path):
    """1.1e7 rows: counted in the pass that finds the encoding, refused at once with the memory it would need."""
    path = tmp_path / "long.csv"
    with open(path, "w") as handle:
        handle.write("t_s,v\n")
        block = "".join(f"{k},{k % 3}\n" for k in range(100_000))
        for _ in range(110):
            handle.write(block)
    proc = run([str(BIN / "squeal-delay"), "tf-metrics", str(path), "--sampling-rate-hz", "1"], tmp_path)
    assert proc.returncode == 2 and "1.1e+07 samples, more than the 1e+07 allowed" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_an_interrupted_sweep_leaves_no_folder_behind(tmp_path):
    """``sweep --results-dir out`` stopped mid-run left an empty ``out/sweeps``: the folders a write makes go with
    it when it fails."""
    import signal
    import time

    (tmp_path / "long.yaml").write_text(
        "sweeps:\n  coupling:\n    start: 1.0e+7\n    stop: 1.0e+8\n    points: 10000000\n"
    )
    command = [str(BIN / "squeal-delay"), "sweep", "--configfile", "long.yaml", "--results-dir", "out", "coupling"]
    proc = subprocess.Popen(command, cwd=tmp_path, stderr=subprocess.PIPE, text=True, preexec_fn=limited)
    time.sleep(3.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert "interrupted; nothing was written" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_an_immutable_results_folder_stops_the_run_before_any_job(tmp_path):
    """``chattr +i results/tables``: a job failed with a traceback there, then Snakemake's clean-up with another."""
    for name in ("Snakefile", "workflow", "config", "data", "notebooks", "envs"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, tmp_path / name)
    tables = tmp_path / "results" / "tables"
    tables.mkdir(parents=True)
    if subprocess.run(["chattr", "+i", str(tables)], capture_output=True).returncode != 0:
        pytest.skip("chattr +i is not permitted here")
    try:
        proc = run([str(BIN / "snakemake"), "--cores", "1", "table1"], tmp_path)
    finally:
        subprocess.run(["chattr", "-i", str(tables)], check=True)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "cannot write in results/tables (Operation not permitted)" in out, out[-2000:]
    assert "Traceback" not in out and not (tmp_path / "results" / "logs").exists()
