"""Squeal as SAE J2521 counts it, on records with known truth: tones of known level and frequency inside and
outside the squeal band, above and below 70 dB(A), and broadband noise and a voice-like harmonic sound as loud."""

import math

import numpy as np
import pytest

from squeal_delay.errors import InputError
from squeal_delay.signals.levels import a_weighting_db
from squeal_delay.signals.noise import (
    NoiseCriteria,
    application_spans,
    noise_test,
    occurrence_percent,
)
from squeal_delay.signals.tonality import critical_band, tones

RATE = 51200.0

#: (start_s, length_s, kind, frequency_hz, rms_pa, expected class)
APPLICATIONS = [
    (1.0, 3.0, "tone", 3100.0, 0.2, "squeal"),
    (5.5, 2.0, "tone", 3100.0, 0.002, "quiet"),
    (9.0, 3.0, "tone", 800.0, 0.3, "low_frequency"),
    (13.0, 2.5, "noise", None, 0.4, "broadband"),
    (17.0, 3.0, "tone", 14000.0, 0.15, "squeal"),
    (21.0, 2.0, "tone", 1300.0, 0.1, "squeal"),
    (24.0, 3.0, "voice", 140.0, 0.4, "broadband"),
    (28.0, 2.0, "tone", 12500.0, 0.1, "quiet"),  # 74 dB SPL, but -4.3 dB A-weighted: 69.7 dB(A)
    (31.0, 2.0, "tone", 17500.0, 0.5, "high_frequency"),
]


def voice(t, f0):
    """Voiced-speech-like: 20 harmonics of a pitch gliding +-25% at 4 Hz (espeak's monotone is steadier)."""
    pitch = f0 * (1 + 0.25 * np.sin(2 * np.pi * 4 * t))
    phase = 2 * np.pi * np.cumsum(pitch) / RATE
    return sum(np.sin(k * phase) / k for k in range(1, 21))


def record(seed=4):
    rng = np.random.default_rng(seed)
    n = int(34 * RATE)
    t = np.arange(n) / RATE
    p = rng.standard_normal(n) * 0.002  # 40 dB of background
    trigger = np.zeros(n)
    for start, length, kind, f, rms, _ in APPLICATIONS:
        a, b = int(start * RATE), int((start + length) * RATE)
        trigger[a:b] = 20.0
        tt = t[a:b] - start
        ramp = np.minimum(1.0, np.minimum(tt, length - tt) / 0.1)  # 0.1 s fades in and out
        if kind == "tone":
            p[a:b] += rms * math.sqrt(2) * np.sin(2 * np.pi * f * tt) * ramp
        elif kind == "noise":
            p[a:b] += rms * rng.standard_normal(b - a) * ramp
        else:
            v = voice(tt, f)
            p[a:b] += rms * v / np.std(v) * ramp
    return p, trigger


def test_every_application_is_found_judged_and_measured():
    p, trigger = record()
    found = noise_test(p, RATE, NoiseCriteria(), trigger=trigger, trigger_above=10.0)
    assert len(found) == len(APPLICATIONS)
    for got, (start, length, kind, f, rms, klass) in zip(found, APPLICATIONS):
        assert abs(got.start_s - start) < 0.05 and abs(got.end_s - (start + length)) < 0.05
        assert got.klass == klass, (start, got)
        if kind == "tone":
            level = 20 * math.log10(rms / 20e-6) + float(a_weighting_db(f))
            if rms > 0.01:  # the tone stands far over the background: its level is the application's
                assert got.peak_level_dBA == pytest.approx(level, abs=0.1)
            assert got.freq_hz == pytest.approx(f, rel=1e-3)
    assert occurrence_percent(found) == pytest.approx(100 * 3 / 9)


def test_the_band_follows_the_rig():
    """1.3 kHz squeals on a full corner (1.25-16 kHz) but is below the band of a rig without one (2-16 kHz)."""
    p, trigger = record()
    a, b = int(21.0 * RATE), int(23.0 * RATE)
    corner = noise_test(p[a:b], RATE, NoiseCriteria())[0]
    bare = noise_test(p[a:b], RATE, NoiseCriteria(band_hz=(2000.0, 16000.0)))[0]
    assert (corner.klass, bare.klass) == ("squeal", "low_frequency")


def test_applications_merge_across_the_hold_off_and_drop_when_short():
    rate = 1000.0
    trigger = np.zeros(10000)
    trigger[1000:2000] = 1  # 1 s
    trigger[2300:3000] = 1  # 0.3 s after: merged with the first (hold-off 0.5 s)
    trigger[5000:5200] = 1  # 0.2 s alone: dropped (minimum 0.5 s)
    trigger[7000:9999] = 1
    assert application_spans(trigger, rate, 0.5) == [(1000, 3000), (7000, 9999)]
    assert application_spans(trigger, rate, 0.5, min_length_s=0.1, hold_off_s=0.1) == [
        (1000, 2000),
        (2300, 3000),
        (5000, 5200),
        (7000, 9999),
    ]
    assert application_spans(np.zeros(100), rate, 0.5) == []


@pytest.mark.parametrize("f0", [500.0, 3000.0, 12000.0, 15000.0])
def test_the_tone_to_noise_ratio_of_a_tone_in_white_noise_is_the_closed_form(f0):
    """A tone of power A^2/2 over white noise of density s^2 / (fs / 2): TNR = 10 lg(A^2 / 2 / (s^2 df_c / (fs/2)))
    with df_c the critical bandwidth at f0 (within 0.3 dB: the noise's own scatter)."""
    rng = np.random.default_rng(1)
    t = np.arange(int(RATE)) / RATE
    x = 0.3 * np.sin(2 * np.pi * f0 * t) + 0.1 * rng.standard_normal(len(t))
    f1, f2 = critical_band(f0)
    expected = 10 * math.log10(0.045 / (0.01 / (RATE / 2) * (f2 - f1)))
    tone = tones(x, RATE)[0]
    assert tone.freq_hz == pytest.approx(f0, rel=1e-4) and tone.prominent
    assert tone.tnr_dB == pytest.approx(expected, abs=0.3)
    assert tone.power == pytest.approx(0.045, rel=0.02)


def test_noise_impacts_and_a_gliding_voice_hold_no_prominent_tone():
    rng = np.random.default_rng(2)
    n = int(RATE)
    impacts = np.where(np.arange(n) % 5120 < 50, rng.standard_normal(n), 0.0)
    for x in (rng.standard_normal(n), impacts, voice(np.arange(n) / RATE, 140.0)):
        assert not any(t.prominent for t in tones(x, RATE))


def test_criteria_out_of_range_are_refused_by_name():
    for kwargs, named in (
        ({"threshold_dBA": math.nan}, "threshold"),
        ({"band_hz": (5000.0, 1000.0)}, "squeal band"),
        ({"window_s": 0.0}, "window"),
    ):
        with pytest.raises(InputError, match=named):
            NoiseCriteria(**kwargs)


def test_the_occurrence_table_counts_by_band_and_by_condition():
    """The record's three squeals at 3.1, 14 and 1.3 kHz fall in the 3.15, 12.5 and 1.25 kHz one-third-octave
    bands; with the brake at 100 C for the first 16 s and at 300 C after, the squeals at 1 s (100 C) and at 17 and
    21 s (300 C) make 1 of 4 and 2 of 5."""
    from squeal_delay.signals.noise import occurrence_table

    p, trigger = record()
    temperature = np.where(np.arange(len(p)) < 16 * RATE, 100.0, 300.0)
    found = noise_test(p, RATE, trigger=trigger, trigger_above=10.0, conditions={"temperature_C": temperature})
    rows = occurrence_table(found, (1250.0, 16000.0), {"temperature_C": [0.0, 200.0, 400.0]})
    overall = rows[0]
    assert (overall["scope"], overall["applications"], overall["squeals"]) == ("overall", 9, 3)
    bands = {round(math.sqrt(r["low"] * r["high"])): r["squeals"] for r in rows if r["scope"] == "third_octave_hz"}
    assert len(bands) == 12 and sum(bands.values()) == 3
    assert bands[3162] == bands[12589] == bands[1259] == 1  # the base-10 centres of 3.15, 12.5 and 1.25 kHz
    by_temperature = [(r["applications"], r["squeals"]) for r in rows if r["scope"] == "temperature_C"]
    assert by_temperature == [(4, 1), (5, 2)]
    assert [r["occurrence_percent"] for r in rows if r["scope"] == "temperature_C"] == [25.0, 40.0]
