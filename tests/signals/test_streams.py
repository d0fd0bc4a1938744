"""A channel read in pieces: any span of a sound file equals the same samples read whole by soundfile."""

import numpy as np
import pytest
import soundfile

from squeal_delay.errors import SignalError
from squeal_delay.signals.streams import ChannelStream, open_stream


def test_spans_and_blocks_of_a_flac_are_its_samples(tmp_path):
    rate = 44100
    x = np.random.default_rng(1).integers(-30000, 30000, size=(300_001, 2)).astype(np.int16)
    soundfile.write(tmp_path / "r.flac", x, rate)
    whole, _ = soundfile.read(tmp_path / "r.flac", dtype="float64")
    stream = open_stream(tmp_path / "r.flac", "2")
    assert (stream.rate_hz, stream.length, stream.channel) == (rate, 300_001, "channel 2 of 2")
    assert np.array_equal(stream.read(12345, 54321), whole[12345:54321, 1])
    assert np.array_equal(np.concatenate(list(stream.blocks(size=77_777))), whole[:, 1])
    assert len(stream.read(299_990, 400_000)) == 11  # clipped to the record


def test_a_truncated_wav_and_a_nan_are_named(tmp_path):
    x = np.sin(np.arange(100_000) / 10.0).astype(np.float32)
    soundfile.write(tmp_path / "w.wav", x, 48000, subtype="FLOAT")
    data = (tmp_path / "w.wav").read_bytes()
    (tmp_path / "cut.wav").write_bytes(data[: len(data) // 2])
    with pytest.raises(SignalError, match="truncated"):
        open_stream(tmp_path / "cut.wav")
    values = np.ones(10)
    values[7] = np.nan
    with pytest.raises(SignalError, match="sample 7 is NaN"):
        ChannelStream.of_array(values, 100.0).read(0, 10)


def test_a_tdms_waveform_past_the_whole_file_limit_is_read_in_spans(tmp_path, monkeypatch):
    """A LabVIEW-style waveform (wf_increment) written by npTDMS in several segments, longer than the whole-file
    readers take (the limit lowered here to keep the file small): its spans are its samples, its unit as written."""
    from nptdms import ChannelObject, TdmsWriter

    import squeal_delay.signals.streams as streams

    monkeypatch.setattr(streams, "MAX_SIGNAL_SAMPLES", 50_000)
    for whole in ("read_signal", "read_recording"):  # the span reader, not the whole-file one, must serve it
        monkeypatch.setattr(streams, whole, lambda *a, **k: pytest.fail("read whole"))
    parts = [np.random.default_rng(k).standard_normal(30_000) for k in range(4)]
    with TdmsWriter(tmp_path / "long.tdms") as writer:
        for part in parts:
            writer.write_segment(
                [ChannelObject("rig", "mic", part, properties={"wf_increment": 1 / 51200, "unit_string": "Pa"})]
            )
    whole = np.concatenate(parts)
    stream = open_stream(tmp_path / "long.tdms", "rig/mic")
    assert (stream.length, stream.rate_hz, stream.unit, stream.channel) == (120_000, 51200.0, "Pa", "rig/mic")
    assert np.array_equal(stream.read(29_000, 61_000), whole[29_000:61_000])  # across segments
    assert np.array_equal(np.concatenate(list(stream.blocks(size=17_000))), whole)
    with pytest.raises(SignalError, match="disagrees"):
        open_stream(tmp_path / "long.tdms", "rig/mic", sampling_rate_hz=48000.0)


def test_an_mdf4_channel_past_the_whole_file_limit_is_read_in_spans(tmp_path, monkeypatch):
    """An ASAM MDF4 logger's file (asammdf), longer than the whole-file readers take (the limit lowered here): its
    spans are its samples, its rate its time master's, its unit as written."""
    from asammdf import MDF, Signal

    import squeal_delay.signals.streams as streams

    monkeypatch.setattr(streams, "MAX_SIGNAL_SAMPLES", 50_000)
    for whole in ("read_signal", "read_recording"):  # the span reader, not the whole-file one, must serve it
        monkeypatch.setattr(streams, whole, lambda *a, **k: pytest.fail("read whole"))
    x = np.random.default_rng(4).standard_normal(120_000)
    t = np.arange(len(x)) / 51200.0
    with MDF(version="4.10") as mdf:
        mdf.append([Signal(x, t, name="mic", unit="Pa"), Signal(np.zeros(len(x)), t, name="pressure_bar", unit="bar")])
        mdf.save(tmp_path / "long.mf4", overwrite=True)
    stream = open_stream(tmp_path / "long.mf4", "mic")
    assert (stream.length, stream.unit) == (120_000, "Pa") and stream.rate_hz == pytest.approx(51200.0, rel=1e-9)
    assert np.array_equal(stream.read(31_000, 97_000), x[31_000:97_000])
    assert np.array_equal(np.concatenate(list(stream.blocks(size=23_456))), x)
    trigger = open_stream(tmp_path / "long.mf4", "pressure_bar", constant_ok=True)
    assert trigger.length == 120_000 and not np.any(trigger.read(0, 1000))
