"""Reading a user's signal file (clear errors for bad files) and the bundled stand-in signal."""

import filecmp
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy.io import wavfile

from squeal_delay.errors import SignalError
from squeal_delay.signals.measured import BurstSpec, burst_signal, read_signal

ROOT = Path(__file__).resolve().parents[2]
STANDIN = ROOT / "data" / "test_signal"


def write_csv(path, t, x, names=("t_s", "accel_m_s2")):
    path.write_text(",".join(names) + "\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, x)))
    return path


def text(path, content):
    path.write_text(content)
    return path


def test_csv_gives_the_rate_from_its_time_column(tmp_path):
    t = np.arange(100) / 1000.0
    s = read_signal(write_csv(tmp_path / "s.csv", t, np.sin(t)))
    assert s.sampling_rate_hz == pytest.approx(1000.0) and len(s.values) == 100


def test_wav_and_npy(tmp_path):
    x = (np.sin(np.arange(800) * 0.3) * 20000).astype(np.int16)
    wavfile.write(tmp_path / "s.wav", 8000, x)
    s = read_signal(tmp_path / "s.wav")
    assert s.sampling_rate_hz == 8000 and np.allclose(s.values, x / 32768)
    np.save(tmp_path / "s.npy", x.astype(float))
    assert read_signal(tmp_path / "s.npy", sampling_rate_hz=8000).duration_s == pytest.approx(0.1)


@pytest.mark.parametrize(
    "make, problem",
    [
        (lambda d: d / "missing.csv", "file not found"),
        (lambda d: text(d / "empty.csv", ""), "empty"),
        (lambda d: write_csv(d / "nan.csv", np.arange(10) / 100, [0.0] * 9 + [float("nan")]), "NaN or infinite"),
        (lambda d: write_csv(d / "inf.csv", np.arange(10) / 100, [0.0] * 9 + [float("inf")]), "NaN or infinite"),
        (lambda d: write_csv(d / "back.csv", [0.0, 0.01, 0.005, 0.02], [0.0] * 4), "does not increase"),
        (lambda d: write_csv(d / "uneven.csv", [0.0, 0.01, 0.02, 0.05], [0.0] * 4), "unevenly spaced"),
        (
            lambda d: write_csv(d / "short.csv", np.arange(10) / 1000, np.sin(np.arange(10))),
            "shorter than one analysis window",
        ),
        (lambda d: (np.save(d / "r.npy", np.zeros(10)), d / "r.npy")[1], "sampling rate"),
        (lambda d: (np.save(d / "m.npy", np.zeros((3, 3))), d / "m.npy")[1], "1-D"),
        (lambda d: text(d / "x.xyz", "1\n"), "unknown file type"),
        (lambda d: text(d / "bad.wav", "RIFFnonsense"), "WAV"),
    ],
)
def test_bad_files_are_named_with_the_problem(tmp_path, make, problem):
    path = make(tmp_path)
    with pytest.raises(SignalError) as err:
        read_signal(path, min_duration_s=0.05)
    assert str(path) in str(err.value) and problem in str(err.value)


def test_unknown_column_is_named(tmp_path):
    path = write_csv(tmp_path / "s.csv", np.arange(100) / 1000, np.zeros(100))
    with pytest.raises(SignalError, match="no column 'force'"):
        read_signal(path, channel="force")


@pytest.mark.slow
def test_the_generator_reproduces_the_committed_stand_in(tmp_path):
    """Same card byte for byte; same samples to 1e-12 relative. numpy's SIMD exp and sin differ by processor in
    the last bit (an AMD EPYC and an Intel Xeon give values one ulp apart), so the CSV text may differ there."""
    subprocess.run([sys.executable, str(STANDIN / "make_test_signal.py"), str(tmp_path)], check=True)
    assert filecmp.cmp(tmp_path / "test_signal.json", STANDIN / "test_signal.json", shallow=False)
    made = pd.read_csv(tmp_path / "test_signal.csv")
    committed = pd.read_csv(STANDIN / "test_signal.csv")
    assert list(made.columns) == list(committed.columns) and len(made) == len(committed)
    for column in committed.columns:
        np.testing.assert_allclose(made[column], committed[column], rtol=1e-12, atol=0, err_msg=column)


def test_the_stand_in_has_its_stated_features():
    s = read_signal(STANDIN / "test_signal.csv", channel="accel_m_s2")
    assert s.sampling_rate_hz == pytest.approx(25600.0) and s.duration_s == pytest.approx(1.0)
    truth = read_signal(STANDIN / "test_signal.csv", channel="true_envelope_m_s2").values
    assert truth.max() == pytest.approx(20.0)
    quiet = s.values[: int(0.1 * s.sampling_rate_hz)]
    assert abs(np.median(quiet) - 0.05) < 0.02  # the sensor offset


def test_burst_peaks_are_one_plus_and_minus_the_harmonic():
    spec = BurstSpec(snr_db=300.0, offset=0.0, harmonic=0.1)
    d = burst_signal(spec)
    plateau = (d["t_s"] > 0.4) & (d["t_s"] < 0.6)
    assert d["value"][plateau].max() == pytest.approx(22.0, rel=1e-4)
    assert -d["value"][plateau].min() == pytest.approx(18.0, rel=1e-4)


def test_a_pipeline_parquet_table_reads_by_column(tmp_path):
    from squeal_delay.io import write_columns

    t = np.arange(200) / 1000.0
    write_columns(tmp_path / "run.parquet", {"t_s": t, "a_m_s2": np.sin(t)})
    s = read_signal(tmp_path / "run.parquet", channel="a_m_s2")
    assert s.sampling_rate_hz == pytest.approx(1000.0) and np.allclose(s.values, np.sin(t))
    with pytest.raises(SignalError, match="no column 'x'"):
        read_signal(tmp_path / "run.parquet", channel="x")


def _excel_csv(path, t, x):
    """As Excel's "CSV UTF-8" writes it: a byte-order mark, CRLF line ends."""
    rows = "".join(f"{a!r},{b!r}\r\n" for a, b in zip(map(float, t), map(float, x)))
    path.write_bytes(("\ufefft_s,accel_m_s2\r\n" + rows).encode("utf-8"))


def _pandas_csv(path, t, x):
    """pandas' to_csv with quoting of every cell and a space after each comma in the header."""
    import csv

    pd.DataFrame({"t_s": t, " accel_m_s2": x}).to_csv(path, index=False, quoting=csv.QUOTE_ALL)


def _clock_csv(path, t, x):
    """Absolute clock times (s since 1970), as a logger stamps them: rounded to 2.4e-7 s at 1.7e9 s."""
    pd.DataFrame({"t_s": 1.7e9 + t, "accel_m_s2": x}).to_csv(path, index=False)


@pytest.mark.parametrize("writer", [_excel_csv, _pandas_csv, _clock_csv])
def test_csv_as_other_tools_write_it(tmp_path, writer):
    t = np.arange(8000) / 8000.0
    x = np.sin(2 * np.pi * 440.0 * t)
    path = tmp_path / "s.csv"
    writer(path, t, x)
    s = read_signal(path, channel="accel_m_s2")
    assert s.sampling_rate_hz == pytest.approx(8000.0, rel=1e-6)
    np.testing.assert_allclose(s.values, x, rtol=0, atol=1e-15)


def test_a_german_excel_csv_is_read(tmp_path):
    """Semicolons, decimal commas, Windows-1252 text and time in ms, as pandas writes what Excel would."""
    t = np.arange(4000) / 8000.0
    x = np.sin(2 * np.pi * 440.0 * t)
    path = tmp_path / "de.csv"
    frame = pd.DataFrame({"Zeit [ms]": t * 1000, "Beschleunigung [m/s\u00b2]": x})
    frame.to_csv(path, sep=";", decimal=",", index=False, encoding="cp1252", float_format="%.9f")
    s = read_signal(path)
    assert s.channel == "Beschleunigung [m/s\u00b2]"
    assert s.sampling_rate_hz == pytest.approx(8000.0, rel=1e-9)
    np.testing.assert_allclose(s.values, x, atol=5e-10)


def _rounded(path, t, x, decimals):
    path.write_text("t_s,v\n" + "".join(f"{a:.{decimals}f},{b!r}\n" for a, b in zip(t, map(float, x))))
    return path


def test_time_stamps_rounded_to_six_decimals_pass_and_a_missing_sample_fails(tmp_path):
    t = np.arange(25600) / 25600.0  # steps of 39.0625 us, written to 1 us
    x = np.sin(2 * np.pi * 1700.0 * t)
    s = read_signal(_rounded(tmp_path / "r.csv", t, x, 6))
    assert s.sampling_rate_hz == pytest.approx(25600.0, rel=1e-6)
    keep = np.arange(len(t)) != 12345
    with pytest.raises(SignalError, match=r"unevenly spaced \(a step of 7.[89]e-05 s at row 12346"):
        read_signal(_rounded(tmp_path / "gap.csv", t[keep], x[keep], 6))


def test_stamps_too_coarse_for_the_rate_need_it_and_a_conflicting_rate_is_named(tmp_path):
    t = np.arange(2560) / 25600.0
    x = np.sin(2 * np.pi * 1700.0 * t)
    coarse = _rounded(tmp_path / "c.csv", t, x, 4)  # 0.1 ms stamps for a 39 us step
    with pytest.raises(SignalError, match="too coarse") as err:
        read_signal(coarse)
    assert err.value.option == "--sampling-rate-hz"
    assert read_signal(coarse, sampling_rate_hz=25600.0).sampling_rate_hz == 25600.0
    with pytest.raises(SignalError, match=r"1000 Hz, disagrees with the time column 't_s', which gives 25600 Hz"):
        read_signal(_rounded(tmp_path / "f.csv", t, x, 9), sampling_rate_hz=1000.0)


def test_excel_unicode_text_utf16_with_tabs_is_read(tmp_path):
    """Excel's "Unicode text" is UTF-16 with a byte-order mark and tabs (it was refused as holding NUL bytes)."""
    t = np.arange(4000) / 8000.0
    x = np.sin(2 * np.pi * 440.0 * t)
    for encoding in ("utf-16", "utf-16-be"):
        path = tmp_path / f"{encoding}.txt"
        text = pd.DataFrame({"Time [s]": t, "Beschleunigung": x}).to_csv(sep="\t", index=False)
        path.write_bytes(("\ufeff" + text).encode(encoding) if encoding.endswith("be") else text.encode(encoding))
        s = read_signal(path)
        assert s.channel == "Beschleunigung" and s.sampling_rate_hz == pytest.approx(8000.0, rel=1e-9)
        np.testing.assert_array_equal(s.values, x)


def test_a_parquet_clock_column_is_read_in_its_ticks(tmp_path):
    """A logger's timestamp column (ns since 1970, ticking in us): the rate from the stamps, judged to the us the
    clock ticks in; a dropped sample is found (timestamps were refused as not numbers)."""
    k = np.arange(25600)
    ns = np.int64(1_700_000_000_000_000_000) + np.round(k * 1e6 / 25600).astype(np.int64) * 1000
    frame = pd.DataFrame({"timestamp": pd.to_datetime(ns), "accel": np.sin(2 * np.pi * 1700.0 * k / 25600)})
    frame.to_parquet(tmp_path / "clock.parquet")
    assert read_signal(tmp_path / "clock.parquet").sampling_rate_hz == pytest.approx(25600.0, rel=1e-6)
    frame.drop(index=5000).to_parquet(tmp_path / "gap.parquet")
    with pytest.raises(SignalError, match=r"unevenly spaced \(a step of 7.9e-05 s at row 5001.*written to 1e-06 s"):
        read_signal(tmp_path / "gap.parquet")


def test_a_row_of_the_wrong_length_past_the_first_lines_is_named_by_its_line(tmp_path):
    rows = "".join(f"{k / 1000!r},{k % 7}\n" for k in range(300))
    path = text(tmp_path / "extra.csv", "t_s,v\n" + rows + "0.3,1,2\n" + rows)
    with pytest.raises(SignalError, match=r"not readable as CSV \(line 302: Expected 2 columns, got 3: 0.3,1,2\)"):
        read_signal(path)
    quoted = text(tmp_path / "quoted.csv", 't_s,v\n0,1\n0.001,"2\n0.002",1\n' + rows)
    with pytest.raises(SignalError, match=r"line 3: Expected 2 columns, got 3: 0.001,\"2 0.002\",1\)"):
        read_signal(quoted)
