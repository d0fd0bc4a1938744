"""Each measurement format, written by its own library (not by ours), read back through the project."""

import numpy as np
import pytest
import soundfile as sf

from squeal_delay.errors import SignalError
from squeal_delay.signals.measured import read_signal

FS = 25600.0
T = np.arange(12800) / FS
PAD = 0.5 * np.sin(2 * np.pi * 1700.0 * T)  # the channel to find
FORCE = 0.2 * np.sin(2 * np.pi * 90.0 * T) + 0.1


def write_tdms(path, with_increment=True):
    from nptdms import ChannelObject, GroupObject, TdmsWriter

    props = {"wf_increment": 1.0 / FS, "wf_start_offset": 0.0} if with_increment else {}
    channels = [
        ChannelObject("Rig", "Force", FORCE, properties=props),
        ChannelObject("Rig", "Pad", PAD, properties=props),
    ]
    if not with_increment:
        channels.insert(0, ChannelObject("Rig", "Time", T))
    with TdmsWriter(str(path)) as writer:
        writer.write_segment([GroupObject("Rig"), *channels])
    return path


def write_mdf(path):
    from asammdf import MDF, Signal

    mdf = MDF(version="4.10")
    mdf.append([Signal(FORCE, T, name="Force", unit="N"), Signal(PAD, T, name="Pad", unit="m/s^2")])
    mdf.save(str(path), overwrite=True)
    mdf.close()
    return path


def write_uff(path, func_type=1):
    import pyuff

    sets = [
        pyuff.prepare_58(
            func_type=func_type,
            rsp_node=k + 1,
            rsp_dir=3,
            ref_node=0,
            ref_dir=0,
            id1=name,
            data=data,
            x=T,
            abscissa_spacing=1,
            abscissa_inc=1.0 / FS,
            abscissa_min=0.0,
            ord_data_type=4,
            orddenom_spec_data_type=0,
            abscissa_spec_data_type=17,
            ordinate_spec_data_type=12,
            z_axis_spec_data_type=0,
        )
        for k, (name, data) in enumerate((("Force", FORCE), ("Pad", PAD)))
    ]
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path


def write_sound(path, subtype):
    sf.write(str(path), np.stack([FORCE, PAD, 0.5 * PAD], axis=1), int(FS), subtype=subtype)
    return path


CASES = [
    ("pad.tdms", write_tdms, "Pad", 1e-15),
    ("pad.tdms", write_tdms, "Rig/Pad", 1e-15),
    ("clock.tdms", lambda p: write_tdms(p, with_increment=False), "Pad", 1e-15),
    ("pad.mf4", write_mdf, "Pad", 1e-15),
    ("pad.uff", write_uff, "Pad", 1e-12),  # ASCII with 13 significant digits
    ("pad.uff", write_uff, "2", 1e-12),
    ("pad24.wav", lambda p: write_sound(p, "PCM_24"), "2", 2**-23),
    ("pad16.wav", lambda p: write_sound(p, "PCM_16"), "2", 2**-15),
    ("padf.wav", lambda p: write_sound(p, "FLOAT"), "2", 1e-7),
    ("pad.flac", lambda p: write_sound(p, "PCM_24"), "2", 2**-23),
    ("pad8.wav", lambda p: write_sound(p, "PCM_U8"), "2", 2**-7),
]


@pytest.mark.parametrize("name, writer, channel, tolerance", CASES, ids=[f"{c[0]}:{c[2]}" for c in CASES])
def test_a_channel_is_read_with_its_rate(tmp_path, name, writer, channel, tolerance):
    s = read_signal(writer(tmp_path / name), channel=channel)
    assert s.sampling_rate_hz == pytest.approx(FS, rel=1e-9)
    np.testing.assert_allclose(s.values, PAD, rtol=0, atol=tolerance)


@pytest.mark.parametrize("name, writer", [("a.tdms", write_tdms), ("a.mf4", write_mdf), ("a.uff", write_uff)])
def test_without_a_channel_the_first_that_is_not_time_is_read(tmp_path, name, writer):
    np.testing.assert_allclose(read_signal(writer(tmp_path / name)).values, FORCE, atol=1e-12)


@pytest.mark.parametrize(
    "name, writer, channel, listed",
    [
        ("a.tdms", write_tdms, "Accel", "'Force', 'Pad'"),
        ("a.mf4", write_mdf, "Accel", "'Force', 'Pad'"),
        ("a.uff", write_uff, "Accel", "'Force', 'Pad'"),
        ("a.wav", lambda p: write_sound(p, "PCM_24"), "4", "has 3"),
        ("a.flac", lambda p: write_sound(p, "PCM_24"), "0", "numbered from 1"),
    ],
)
def test_an_unknown_channel_lists_the_channels_there_are(tmp_path, name, writer, channel, listed):
    with pytest.raises(SignalError, match=listed) as err:
        read_signal(writer(tmp_path / name), channel=channel)
    assert str(tmp_path / name) in str(err.value) and err.value.option == "--channel"


def _cut(path, keep=0.5):
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])
    return path


@pytest.mark.parametrize(
    "name, make, problem",
    [
        ("cut.wav", lambda p: _cut(write_sound(p, "PCM_24")), "truncated"),
        ("cut.flac", lambda p: _cut(write_sound(p, "PCM_24")), "truncated or damaged"),
        ("cut.tdms", lambda p: _cut(write_tdms(p), 0.3), "TDMS file is truncated"),
        ("junk.mf4", lambda p: (p.write_bytes(b"MDF     4.10    " + bytes(200)), p)[1], "MDF"),
        ("junk.flac", lambda p: (p.write_bytes(b"fLaC" + bytes(100)), p)[1], "FLAC"),
        ("frf.uff", lambda p: write_uff(p, func_type=4), "FRF, not a time response"),
        ("cut.uff", lambda p: _cut(write_uff(p), 0.01), "no complete data set"),
    ],
)
def test_a_damaged_or_wrong_file_is_named_with_the_problem(tmp_path, name, make, problem):
    path = make(tmp_path / name)
    with pytest.raises(SignalError, match=problem) as err:
        read_signal(path)
    assert str(path) in str(err.value)
