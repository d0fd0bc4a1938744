"""Calibrated levels against IEC 61672-1: its tabulated A-weighting at the one-third-octave centres, its tone-burst
response of the Fast time weighting, a 94 dB calibrator, and Parseval's theorem for white noise."""

import math

import numpy as np
import pytest

from squeal_delay.errors import InputError
from squeal_delay.signals.levels import (
    AWeighting,
    Calibration,
    a_weighted,
    a_weighting_db,
    fast_level,
)

#: IEC 61672-1:2013 Table 3: A-weighting (dB) at the nominal one-third-octave frequencies 10 Hz .. 20 kHz,
#: computed at the exact base-10 centres 1000 * 10^((n - 30) / 10) and rounded to 0.1 dB.
IEC_A_DB = [
    -70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1, -16.1, -13.4, -10.9, -8.6, -6.6,
    -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2, 1.3, 1.2, 1.0, 0.5, -0.1, -1.1, -2.5, -4.3, -6.6, -9.3,
]  # fmt: skip
CENTRES_HZ = 1000.0 * 10.0 ** ((np.arange(10, 44) - 30) / 10.0)


def gain_db(x, y, f, rate):
    """The gain of y over x at frequency f, by least squares on sin and cos (no window, no leakage)."""
    t = np.arange(len(x)) / rate
    basis = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    ax = np.linalg.lstsq(basis, x, rcond=None)[0]
    ay = np.linalg.lstsq(basis, y, rcond=None)[0]
    return 20 * math.log10(np.hypot(*ay) / np.hypot(*ax))


def test_the_a_weighting_is_the_standards_table():
    assert a_weighting_db(CENTRES_HZ) == pytest.approx(IEC_A_DB, abs=0.05)  # the table's rounding
    assert float(a_weighting_db(1000.0)) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("rate_hz", [51200.0, 48000.0, 44100.0])
def test_the_weighted_signal_has_the_tables_gain_at_every_centre_up_to_0_9_nyquist(rate_hz):
    """Tones at each centre through the block-wise weighting (blocks of 0.3 s): the table to its rounding, far
    inside class 1's tolerances (+-1.1 dB at 1 kHz, +3.5/-17 dB at 16 kHz)."""
    for f, want in zip(CENTRES_HZ, IEC_A_DB):
        if f > 0.9 * rate_hz / 2:
            continue
        duration = max(2.0, 40.0 / f)
        t = np.arange(int(duration * rate_hz)) / rate_hz
        x = np.sin(2 * np.pi * f * t + 0.3)
        y = a_weighted(x, rate_hz, block_samples=int(0.3 * rate_hz))
        inner = slice(int(0.5 * rate_hz), -int(0.5 * rate_hz))  # away from the record's start and end
        assert gain_db(x[inner], y[inner], f, rate_hz) == pytest.approx(want, abs=0.051), f


def test_blocks_of_any_size_give_the_same_signal():
    rate = 25600.0
    x = np.random.default_rng(3).standard_normal(int(7.3 * rate))
    whole = a_weighted(x, rate, block_samples=len(x))
    for size in (1000, 4096, 77777):
        assert np.max(np.abs(a_weighted(x, rate, block_samples=size) - whole)) < 1e-7  # of a unit variance
    w = AWeighting(rate)
    parts = [w.push(x[i : i + 12345]) for i in range(0, len(x), 12345)] + [w.finish()]
    assert sum(len(p) for p in parts) == len(x)


@pytest.mark.parametrize(
    "burst_ms, delta_db",
    [(1000, 0.0), (500, -0.1), (200, -1.0), (100, -2.6), (50, -4.8), (20, -8.3), (10, -11.1), (5, -14.1),
     (2, -18.0), (1, -21.0), (0.5, -24.0), (0.25, -27.0)],
)  # fmt: skip
def test_the_fast_response_to_a_tone_burst_is_the_standards(burst_ms, delta_db):
    """IEC 61672-1 Table 4: LAFmax of a 4 kHz tone burst below the steady tone's level, 10 lg(1 - e^(-T/0.125 s))
    rounded to 0.1 dB. Without frequency weighting (LZF) the time weighting alone gives it; A-weighted, a short
    burst's spread spectrum loses a little more (0.12 dB at 0.25 ms), inside class 1's +1.0/-3.0 dB."""
    rate = 64000.0  # 16 samples a cycle: every burst is a whole number of cycles, as the standard's are
    steady = np.sin(2 * np.pi * 4000.0 * np.arange(int(3 * rate)) / rate)
    n = int(round(burst_ms * 1e-3 * rate))
    x = np.zeros(int(2.5 * rate))
    x[int(0.5 * rate) : int(0.5 * rate) + n] = steady[:n]
    exact = 10 * math.log10(1 - math.exp(-n / rate / 0.125))
    assert exact == pytest.approx(delta_db, abs=0.05)
    for weighting, tolerance in (("Z", (0.02, 0.02)), ("A", (1.0, 3.0))):
        reference = fast_level(steady, rate, weighting=weighting).max_dB
        got = fast_level(x, rate, weighting=weighting).max_dB - reference
        assert exact - tolerance[1] <= got <= exact + tolerance[0], (weighting, got, exact)


def test_a_94_db_calibrator_reads_94_db_in_pascal_and_in_volt():
    """1 Pa rms at 1 kHz is 93.98 dB re 20 uPa; A-weighting is 0 dB there. A microphone of 50 mV/Pa gives 50 mV."""
    rate = 48000.0
    pa = math.sqrt(2) * np.sin(2 * np.pi * 1000.0 * np.arange(int(2 * rate)) / rate)
    level = fast_level(pa, rate)
    assert level.max_dB == pytest.approx(20 * math.log10(1 / 20e-6), abs=0.01)
    volts = 0.05 * pa
    assert fast_level(Calibration("sound_pressure", "V", 0.05).to_si(volts), rate).max_dB == pytest.approx(
        level.max_dB, abs=1e-9
    )


def test_white_noise_has_the_level_parsevals_theorem_gives():
    """LAeq of white noise of variance s^2 at rate fs: s^2 times the mean of |A(f)|^2 over 0 .. fs/2 (the tapered
    top tenth contributes what its weight says); the Fast mean square settles to it."""
    rate = 51200.0
    x = np.random.default_rng(5).standard_normal(int(20 * rate)) * 0.2
    y = a_weighted(x, rate)
    f = np.linspace(0, 0.9 * rate / 2, 200001)
    expected = 0.04 * np.mean(10 ** (a_weighting_db(np.maximum(f, 1e-9)) / 10)) * 0.9
    top = np.linspace(0.9 * rate / 2, rate / 2, 20001)
    taper = (0.5 * (1 + np.cos(np.pi * (top - top[0]) / (top[-1] - top[0])))) ** 2
    expected += 0.04 * np.mean(10 ** (a_weighting_db(top) / 10) * taper) * 0.1
    assert np.mean(y[int(rate) :] ** 2) == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize(
    "kwargs, named",
    [
        ({"quantity": "sound_pressure", "unit": "V"}, "sensitivity"),
        ({"quantity": "sound_pressure", "unit": "V", "sensitivity": -0.05}, "sensitivity"),
        ({"quantity": "sound_pressure", "unit": "Pa", "sensitivity": 0.05}, "takes no sensitivity"),
        ({"quantity": "acceleration", "unit": "Pa"}, "in m/s\\^2 or in V"),
        ({"quantity": "loudness", "unit": "Pa"}, "quantity must be one of"),
    ],
)
def test_a_calibration_that_cannot_be_is_refused_by_name(kwargs, named):
    with pytest.raises(InputError, match=named):
        Calibration(**kwargs)
