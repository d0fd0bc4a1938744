"""Time-frequency estimators and metrics (Sec. 5) on signals with known truth, at 30 dB SNR."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from squeal_delay.signals.events import tf_metrics
from squeal_delay.signals.measured import BurstSpec, burst_signal
from squeal_delay.signals.timefreq import (
    METRIC_KEYS,
    bandpass,
    fit_damped_sinusoid,
    hilbert_frequency,
    psd_peak_frequency,
    ridge,
    spectrogram,
    zero_crossing_frequency,
)

FS = 25600.0


def tone(f, seconds=0.5, snr_db=30.0, seed=1):
    t = np.arange(int(seconds * FS)) / FS
    rng = np.random.default_rng(seed)
    return t, np.cos(2 * np.pi * f * t + 0.3) + rng.standard_normal(len(t)) / math.sqrt(2) / 10 ** (snr_db / 20)


def test_ridge_finds_a_tone_to_a_fraction_of_a_bin():
    t, x = tone(1733.4)
    spec = spectrogram(x, FS, 0.1, 0.01)
    f, _ = ridge(spec, 1000, 2500)
    assert 1 / 0.1 == pytest.approx(10.0)  # the window's resolution is 10 Hz...
    assert np.max(np.abs(f - 1733.4)) < 1.0  # ...the refined ridge is within 1 Hz


def test_hilbert_and_zero_crossings_follow_a_chirp():
    t = np.arange(int(0.4 * FS)) / FS
    f_true = 1700 + 200 * t  # Hz
    x = np.cos(2 * np.pi * (1700 * t + 100 * t**2))
    band = bandpass(x, FS, 1200, 2300)
    env, f_inst = hilbert_frequency(band, FS)
    inner = slice(int(0.05 * FS), int(0.35 * FS))  # away from the filter's start and end transients
    assert np.max(np.abs(f_inst[inner] - f_true[inner])) < 1.5  # Hz: under 0.1%
    tz, fz = zero_crossing_frequency(band, FS)
    keep = (tz > 0.05) & (tz < 0.35)
    assert np.max(np.abs(fz[keep] - (1700 + 200 * tz[keep]))) < 1.5
    assert np.allclose(env[inner], 1.0, atol=0.01)


def test_damped_sinusoid_fit_is_exact_for_one_mode():
    t = np.arange(2000) / FS
    x = 3e-6 * np.exp(-42.0 * t) * np.cos(2 * np.pi * 1650.0 * t + 1.0)
    sigma, f = fit_damped_sinusoid(t, x)
    assert sigma == pytest.approx(-42.0, rel=1e-9) and f == pytest.approx(1650.0, rel=1e-12)


def test_psd_peak_of_a_tone():
    t, x = tone(1220.78, seconds=1.0)
    assert psd_peak_frequency(t, x) == pytest.approx(1220.78, abs=0.05)


def check_metrics(spec):
    s = burst_signal(spec)
    m = tf_metrics(s["value"], spec.sampling_rate_hz)
    truth = spec.truth()
    for key in ("f_grow_hz", "f_bounded_hz"):
        assert m.values[key] == pytest.approx(truth[key], rel=2e-3), key
    assert abs(m.values["t_bounded_s"] - truth["t_bounded_s"]) <= 2e-3
    fade = m.details["fade_window_s"]
    window = (s["t_s"] >= fade[0]) & (s["t_s"] <= fade[1])
    assert m.values["f_fade_hz"] == pytest.approx(np.mean(s["true_freq_hz"][window]), rel=2e-3)
    assert m.values["asymmetry"] == pytest.approx(truth["asymmetry"], rel=0.03)
    drop = (m.values["f_grow_hz"] - m.values["f_bounded_hz"]) / m.values["f_grow_hz"]
    assert m.values["drop_rel"] == pytest.approx(drop, rel=1e-12)
    return m


def test_metrics_recover_the_truth_of_the_default_burst():
    check_metrics(BurstSpec())


@settings(max_examples=12, deadline=None, derandomize=True)
@given(
    f_grow=st.floats(1200.0, 2400.0),
    drop=st.floats(0.01, 0.06),
    growth=st.floats(40.0, 150.0),
    decay=st.floats(15.0, 60.0),
    harmonic=st.floats(0.0, 0.2),
    seed=st.integers(0, 2**16),
    reciprocating=st.sampled_from([0.0, 0.5]),
)
@pytest.mark.slow
def test_metrics_recover_the_truth_at_30_db(f_grow, drop, growth, decay, harmonic, seed, reciprocating):
    spec = BurstSpec(
        f_grow_hz=f_grow,
        f_bounded_hz=f_grow * (1 - drop),
        growth_1_s=growth,
        decay_1_s=decay,
        harmonic=harmonic,
        seed=seed,
        reciprocating_hz=reciprocating,
        snr_db=30.0,
    )
    check_metrics(spec)


def test_a_burst_that_starts_bounded_has_no_growth():
    spec = BurstSpec(t_bounded_s=0.0, t_fade_s=0.5, decay_1_s=40.0)
    m = tf_metrics(burst_signal(spec)["value"], FS).as_dict()
    assert m["f_bounded_hz"] == pytest.approx(1690.0, rel=2e-3) and m["f_fade_hz"] is not None
    for key in ("f_grow_hz", "t_bounded_s", "drop_rel"):
        assert m[key] is None and key in m["reasons"]


def test_a_burst_still_growing_at_the_end_has_no_plateau():
    spec = BurstSpec(t_bounded_s=1.02, t_fade_s=2.0, growth_1_s=60.0)  # ends at 30% of A_b, still rising
    m = tf_metrics(burst_signal(spec)["value"], FS).as_dict()
    assert m["f_grow_hz"] == pytest.approx(1730.0, rel=2e-3)
    for key in ("f_bounded_hz", "t_bounded_s", "drop_rel", "asymmetry", "f_fade_hz"):
        assert m[key] is None and key in m["reasons"]
    assert "the record ends while the event grows" in m["reasons"]["f_bounded_hz"]


def test_noise_alone_has_no_metrics():
    rng = np.random.default_rng(7)
    m = tf_metrics(rng.standard_normal(int(0.5 * FS)), FS).as_dict()
    assert all(m[k] is None for k in METRIC_KEYS)
    assert set(m["reasons"]) == set(METRIC_KEYS)


@pytest.mark.parametrize("window_s, hop_s", [(0.05, 0.005), (0.02, 0.002), (0.005, 0.0005)])
def test_spectrogram_frames_lie_inside_the_signal_and_the_track_is_the_whole_spectrograms(window_s, hop_s):
    """Every frame kept lies within the record (the first was centred at t = 0, half of it padding); and the
    ridge, computed a block of frames at a time, equals the whole spectrogram's, bit for bit."""
    from squeal_delay.signals import timefreq

    t, x = tone(1700.0, seconds=2.0)
    spec = spectrogram(x, FS, window_s, hop_s, zero_pad=2)
    n = int(round(window_s * FS))
    assert spec.t_s[0] - n / 2 / FS >= -1.5 / FS and spec.t_s[-1] + n / 2 / FS <= t[-1] + 2 / FS  # a sample: centring
    assert len(spec.t_s) == 1 + (len(x) - n) // int(round(hop_s * FS))
    f_ridge, p_ridge = ridge(spec, 400.0, 10_000.0)
    original = timefreq._TRACK_BLOCK_VALUES
    try:
        timefreq._TRACK_BLOCK_VALUES = 50_000  # many blocks
        track = timefreq.ridge_track(x, FS, window_s, hop_s, 400.0, 10_000.0, zero_pad=2)
    finally:
        timefreq._TRACK_BLOCK_VALUES = original
    inside = (spec.f_hz >= 400.0) & (spec.f_hz <= 10_000.0)
    assert np.array_equal(track.t_s, spec.t_s) and np.array_equal(track.f_hz, f_ridge)
    assert np.array_equal(track.power, p_ridge)
    assert np.array_equal(track.band_median, np.median(spec.power[inside], axis=0))


@pytest.mark.parametrize(
    "rate_hz, window, hop, zero_pad, samples",
    [(25600, 400, 100, 4, 25600), (51200, 1024, 256, 2, 100000), (20000, 333, 77, 4, 30001), (25600, 64, 1, 4, 5000),
     (44100, 2205, 441, 1, 200000), (25600, 257, 64, 3, 20000)],
)  # fmt: skip
def test_the_batched_frames_are_scipys_spectrogram_byte_for_byte(rate_hz, window, hop, zero_pad, samples):
    """ridge_track's frames (timefreq._frame_power, the FFTs of a batch of frames at once) against scipy's
    ShortTimeFFT.spectrogram, which takes them a frame at a time: the frames inside the signal, a block of them,
    frames that reach past either end (zero-padded), and more frames than one batch."""
    from scipy import signal

    from squeal_delay.signals.timefreq import _FFT_BATCH, _frame_power

    x = np.random.default_rng(window).standard_normal(samples)
    sft = signal.ShortTimeFFT(
        signal.windows.hann(window, sym=False), hop=hop, fs=rate_hz, mfft=zero_pad * window, scale_to="psd"
    )
    first, last = sft.lower_border_end[1], sft.upper_border_begin(samples)[1]
    ranges = [(first, last), (first, min(first + 37, last)), (sft.p_min, sft.p_max(samples))]
    assert max(p1 - p0 for p0, p1 in ranges) > _FFT_BATCH
    for p0, p1 in ranges:
        assert np.array_equal(
            _frame_power(x, sft.win, hop, zero_pad * window, p0, p1), sft.spectrogram(x, p0=p0, p1=p1)
        )


def test_a_cached_butterworth_design_is_scipys_and_a_copy():
    from scipy import signal

    from squeal_delay.signals.timefreq import butter_sos

    for args in ((4, (1200.0, 2400.0), "bandpass", 25600.0), (4, 35.0, "highpass", 51200.0)):
        want = signal.butter(args[0], args[1], btype=args[2], fs=args[3], output="sos")
        first = butter_sos(*args)
        assert np.array_equal(first, want)
        first[:] = 0.0  # what a caller does to its copy does not reach the next one
        assert np.array_equal(butter_sos(*args), want)


def test_a_spectrogram_without_a_whole_window_is_refused_by_name():
    """400 samples, a 400-sample window every 3 samples: the only frames that start inside the signal reach past
    its end (scipy's spectrogram raised its own ValueError here)."""
    from squeal_delay.errors import InputError
    from squeal_delay.signals.timefreq import spectrogram

    fs = 25600.0
    with pytest.raises(InputError) as err:
        spectrogram(np.ones(400), fs, 400 / fs, 3 / fs)
    assert err.value.parameter == "window_s" and "wholly inside" in str(err.value)
    assert spectrogram(np.ones(401), fs, 400 / fs, 3 / fs).power.shape[1] == 1
