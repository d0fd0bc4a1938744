"""Squeal events in a record: found and measured against records of closed-form events with known truth,
against the characteristic roots for a simulation, and never in noise alone."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from squeal_delay.model.mode import ModeParameters
from squeal_delay.signals.events import squeal_events
from squeal_delay.signals.measured import EventSpec, RecordSpec, random_record, record_signal
from squeal_delay.stability.spectrum import rightmost_roots

ASYMMETRY = 1.12 / 0.88  # the generator's harmonic 0.12: peaks 1 +- 0.12
EDGE_S = 0.01  # the first and last 5 ms are lost to the filters; the extent is averaged over 10 ms


def detect(spec):
    s = record_signal(spec)
    return squeal_events(s["value"], spec.sampling_rate_hz)


def match(spec, events):
    """Pairs (true event, its extent, the one detected event overlapping it); asserts none is missed, split or
    spurious."""
    pairs, used = [], set()
    for e in spec.events:
        a, b = e.extent_s(spec.duration_s)
        hits = [i for i, d in enumerate(events) if min(b, d.end_s) - max(a, d.start_s) > 0]
        assert len(hits) == 1, (spec.seed, "missed or split", (a, b), [(d.start_s, d.end_s) for d in events])
        used.add(hits[0])
        pairs.append((e, (a, b), events[hits[0]]))
    spurious = [(d.start_s, d.end_s, d.peak_level) for i, d in enumerate(events) if i not in used]
    assert not spurious, (spec.seed, "spurious", spurious)
    return pairs


@pytest.fixture(scope="module")
def seeded_set():
    """220 seeded random records at 30 dB SNR: 0 to 3 events each, some under way at the start or end."""
    return [(spec, detect(spec)) for spec in map(random_record, range(220))]


@pytest.mark.slow
def test_no_event_is_missed_split_or_spurious_in_220_random_records(seeded_set):
    true_count = sum(len(spec.events) for spec, _ in seeded_set)
    empty = sum(1 for spec, _ in seeded_set if not spec.events)
    assert true_count >= 250 and empty >= 30  # the set holds many events and many records without any
    for spec, events in seeded_set:
        match(spec, events)


@pytest.mark.slow
def test_events_are_measured_to_the_stated_accuracy(seeded_set):
    checked = {"start": 0, "end": 0, "f_grow": 0, "t_bounded": 0, "plateau": 0}
    for spec, events in seeded_set:
        for e, (a, b), d in match(spec, events):
            m, reasons = d.metrics.values, d.metrics.reasons
            plateau = min(e.t_fade_s, spec.duration_s) - max(e.t_bounded_s, 0.0)
            if plateau >= 0.05:
                assert m["f_bounded_hz"] == pytest.approx(e.f_bounded_hz, rel=2e-3)
                assert m["asymmetry"] == pytest.approx(ASYMMETRY, rel=0.03)
                checked["plateau"] += 1
            elif e.t_bounded_s < 0 and m.get("f_bounded_hz") is None:  # the record starts as it fades
                assert "plateau is not recorded" in reasons["f_bounded_hz"]
            if a > EDGE_S and plateau >= 0.05:  # an extent is relative to the bounded level the record shows
                assert abs(d.start_s - a) <= 0.005 and not d.from_record_start
                checked["start"] += 1
                assert m["f_grow_hz"] == pytest.approx(e.f_grow_hz, rel=2e-3)
                assert abs(m["t_bounded_s"] - e.t_bounded_s) <= 0.002
                assert m["drop_rel"] == pytest.approx((e.f_grow_hz - e.f_bounded_hz) / e.f_grow_hz, abs=2e-3)
                checked["f_grow"] += 1
                checked["t_bounded"] += 1
            elif a < 0.005:
                assert d.from_record_start and d.start_s == 0.0
            if b < spec.duration_s - EDGE_S and plateau >= 0.05:
                assert abs(d.end_s - b) <= 0.005 and not d.to_record_end
                checked["end"] += 1
            elif b > spec.duration_s - 0.005:
                assert d.to_record_end
    assert min(checked.values()) >= 150, checked


@pytest.mark.parametrize(
    "events, reasons",
    [
        ((EventSpec(-1.0, 5.0, 1730, 1690),), {"f_grow_hz": "record starts during", "f_fade_hz": "record ends during"}),
        ((EventSpec(-1.0, 0.5, 1730, 1690),), {"f_grow_hz": "record starts during"}),
        ((EventSpec(0.3, 5.0, 1730, 1690),), {"f_fade_hz": "record ends during"}),
    ],
    ids=["throughout", "from-the-first-sample", "to-the-last-sample"],
)
def test_a_record_that_squeals_at_its_ends_has_one_event_and_says_what_it_lacks(events, reasons):
    spec = RecordSpec(events)
    (found,) = detect(spec)
    m = found.metrics.as_dict()
    assert m["f_bounded_hz"] == pytest.approx(1690.0, rel=1e-4)
    for key, why in reasons.items():
        assert m[key] is None and why in m["reasons"][key]


@pytest.mark.slow
def test_noise_alone_has_no_event():
    for seed in range(20):
        spec = RecordSpec((), duration_s=2.0, noise_rms=1.0, seed=seed)
        assert detect(spec) == []


def test_an_absolute_threshold_keeps_only_what_reaches_it():
    spec = RecordSpec((EventSpec(0.3, 0.5, 1730, 1690, 20.0), EventSpec(1.0, 1.2, 3100, 3050, 4.0)), duration_s=1.6)
    s = record_signal(spec)
    assert len(squeal_events(s["value"], spec.sampling_rate_hz)) == 2
    (loud,) = squeal_events(s["value"], spec.sampling_rate_hz, threshold=10.0)
    assert loud.center_freq_hz == pytest.approx(1690.0, rel=1e-3)


@pytest.mark.slow
def test_the_simulated_squeal_grows_at_the_rightmost_root_frequency(tmp_path):
    """Issue 12's case: simulate's own output (squealing from the impulse to its last sample) is one event,
    growing at the frequency of the rightmost characteristic root (collocation + Newton, an independent method)."""
    import pandas as pd

    out = tmp_path / "c.parquet"
    args = ["--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling", "3e7", "--delay", "0.0003"]
    subprocess.run(
        [str(Path(sys.executable).parent / "squeal-delay"), "simulate", *args, "--duration", "0.4"]
        + ["--contact-separation", "--normal-force", "50", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    run = pd.read_parquet(out)
    (event,) = squeal_events(run["a_m_s2"].to_numpy(), 1.0 / (run["t_s"][1] - run["t_s"][0]))
    root = rightmost_roots(ModeParameters(1500.0, 0.005, 3e7), 0.0003, 1)[0]
    f_root = abs(root.value.imag) / (2 * math.pi)
    m = event.metrics.values
    assert m["f_grow_hz"] == pytest.approx(f_root, rel=2e-3)
    assert event.to_record_end and m["f_bounded_hz"] < m["f_grow_hz"]  # the drop Sec. 4.2.1 describes


@pytest.mark.slow
def test_two_tones_at_once_are_two_events_and_a_slow_trend_or_low_tone_is_none():
    fs = 25600.0
    t = np.arange(int(2 * fs)) / fs
    noise = 0.01 * np.random.default_rng(0).standard_normal(len(t))
    both = squeal_events(np.sin(2 * np.pi * 1700 * t) + np.sin(2 * np.pi * 3100 * t) + noise, fs)
    assert sorted(round(e.center_freq_hz) for e in both) == [1700, 3100]
    for slow in (np.sin(t), np.sin(2 * np.pi * 30 * t) + noise, 5 * t + noise):  # a trend, a groan, a ramp
        assert squeal_events(slow, fs) == []


def test_a_rate_too_low_for_squeal_is_refused_with_the_reason():
    noise = np.random.default_rng(1).standard_normal(3000)
    with pytest.raises(ValueError, match="a sampling rate of 300 Hz cannot show squeal"):
        squeal_events(noise, 300.0)
    with pytest.raises(ValueError, match="time column in ms"):
        squeal_events(noise, 25.6)  # a 0.05 s window of 1.3 samples


def test_a_record_of_too_few_frames_is_refused_not_judged():
    """Two frames cannot tell a tone from noise: the search refuses, naming the window, instead of saying
    'no squeal'."""
    from squeal_delay.errors import InputError
    from squeal_delay.signals.events import MIN_FRAMES, default_hop_s

    fs = 25600.0
    t = np.arange(int(0.0065 * fs)) / fs
    with pytest.raises(InputError, match="spectrogram frames") as caught:
        squeal_events(np.sin(2 * np.pi * 1700 * t), fs, window_s=0.005)
    assert caught.value.parameter == "window_s"
    assert MIN_FRAMES == 8 and default_hop_s(0.05) == 0.005 and default_hop_s(0.005) == 0.0005
