"""Squeal events in a recording (paper Sec. 5, extended from one burst to what a test rig records).

A recording may squeal from its first sample, to its last, throughout, several times, or not at all. The
noise floor is therefore never taken from the level's distribution over time (a record that squeals for
most of its length has no quiet stretch to take it from); it is taken across frequency, where a squeal is a
narrow peak and the rig's broadband noise is everywhere.

Detection (:func:`squeal_events`; the definitions are also in docs/timefrequency.md)
------------------------------------------------------------------------------------
1. Spectrogram (Hann window ``window_s``, hop ``hop_s``). In each frame the tonal peak P is the largest power
   density between max(200 Hz, 5 / window_s) and 0.45 fs, the signal high-passed at 100 Hz; the broadband floor N is the
   median over frames of each frame's median power density over that range, robust to the tonal peaks, which
   occupy few bins.
2. A frame is *tonal* when P >= 100 N (20 dB: the largest of some 600 independent noise bins lies about
   10 dB over their median), P >= 1e-8 of the record's largest P (so the round-off tail of a noise-free
   simulation is not an event) and the tone's power P ENBW is at least 1e-8 of the record's variance. With an
   absolute ``threshold`` (the signal's unit, the amplitude of the tonal component) a frame is tonal when its
   peak amplitude sqrt(2 P ENBW) reaches it instead.
3. Tonal frames in a row, gaps of up to two frames closed, form a candidate; a jump of the ridge frequency by
   more than 10% between neighbouring tonal frames starts a new one. Candidates shorter than two frames
   are dropped.
4. Each candidate's centre frequency f_c is the median ridge over its frames within 6 dB of its loudest. The
   signal is band-passed to f_c (1 +- 0.25); its Hilbert envelope A(t), smoothed over two periods, and its
   peak A_pk within the candidate give its bounded level A_ref, the median of A where A >= 0.7 A_pk, and the
   event's extent: the stretch around the peak where A, averaged over 10 ms, is >= max(0.1 A_ref, 3 eta),
   eta = sqrt(pi/2 B N / ln 2) being the mean envelope of the band's noise (bandwidth B; N / ln 2 turns the
   median of an exponential into its mean). The frames the extent covers are removed and the rest of the
   candidate is searched again (a second event can follow the first's fading tail without a quiet gap). An
   extent that reaches the first or last valid sample of the record (the first and last 5 ms are lost to the
   filters) is flagged, and starts or ends there: the event was already under way, or still is. The extent is
   relative to the level the record shows: for an event whose plateau lies outside the record it is not the
   one its own bounded level would give.
5. An extent shorter than 20 ms, or whose peak rises less than 10 dB (a factor 3) over its level, is dropped:
   a noise peak on a fading tail. Overlapping extents at the same frequency (within 10%) are one event, the
   louder's: the search from a fading tail reaches back into the event it belongs to.

Each event then gets the six metrics of :mod:`squeal_delay.signals.timefreq` over its extent, with eta as the noise
floor. A metric the event does not show is None with the reason; an event under way at the record's start
has no growth, one under way at its end no fade.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.signals.timefreq import (
    METRIC_KEYS,
    TFMetrics,
    _power_of_two_scale,
    bandpass,
    butter_sos,
    check_window,
    ridge_track,
)

__all__ = [
    "DEFAULT_PROMINENCE",
    "DEFAULT_HOP_S",
    "MIN_FRAMES",
    "default_hop_s",
    "SquealEvent",
    "EVENT_COLUMNS",
    "squeal_events",
    "burst_metrics",
    "tf_metrics",
    "loudest_metrics",
]

#: The lowest frequency searched (Hz): squeal is a tone of kilohertz; below a few hundred hertz brakes groan and
#: moan, and a window's leakage of a slow trend or a low tone would stand out of the noise like a squeal.
MIN_FREQUENCY_HZ = 200.0

#: A tonal frame's peak over the broadband floor (power ratio): 20 dB.
DEFAULT_PROMINENCE = 100.0

#: The spectrogram hop for windows of 50 ms and longer, s (shorter windows hop a tenth of their length).
DEFAULT_HOP_S = 0.005

#: The fewest spectrogram frames a record is judged from: an event needs two tonal frames, gaps of two are
#: closed, and the noise floor is a median over the frames.
MIN_FRAMES = 8

#: An event's extent: where its envelope is at least this fraction of its peak (-20 dB).
EXTENT_LEVEL = 0.1

#: The shortest event (s): four hops of the default spectrogram; squeal lasts tens of milliseconds or more. A
#: window under 50 ms scales it down in proportion (as it does the hop, :func:`default_hop_s`).
MIN_EVENT_S = 0.02

#: How far an event's peak must rise over its extent's level (amplitude ratio, about 10 dB).
RISE = 3.0

#: Columns of an event table (:meth:`SquealEvent.row`), the six metrics last.
EVENT_COLUMNS = (
    "event",
    "start_s",
    "end_s",
    "peak_level",
    "center_freq_hz",
    "from_record_start",
    "to_record_end",
    "f_grow_hz",
    "f_bounded_hz",
    "drop_rel",
    "t_bounded_s",
    "f_fade_hz",
    "asymmetry",
)


@dataclass(frozen=True)
class SquealEvent:
    """One squeal event: its extent (s), peak envelope (the signal's unit), centre frequency (Hz), whether it
    was under way at the record's start or end, and its metrics (:class:`squeal_delay.signals.timefreq.TFMetrics`)."""

    start_s: float
    end_s: float
    peak_level: float
    center_freq_hz: float
    from_record_start: bool
    to_record_end: bool
    metrics: object = field(repr=False)

    def as_dict(self) -> dict:
        return {
            "start_s": self.start_s,
            "end_s": self.end_s,
            "peak_level": self.peak_level,
            "center_freq_hz": self.center_freq_hz,
            "from_record_start": self.from_record_start,
            "to_record_end": self.to_record_end,
            **self.metrics.as_dict(),
        }

    def row(self, index: int) -> dict:
        """The event as a row of :data:`EVENT_COLUMNS` (``index`` from 1)."""
        values = self.as_dict()
        return {"event": index, **{k: values.get(k) for k in EVENT_COLUMNS[1:]}}


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    padded = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def _close_gaps(mask: np.ndarray, max_gap: int) -> np.ndarray:
    out = np.asarray(mask, dtype=bool).copy()
    runs = _runs(out)
    for (_, stop), (start, _) in zip(runs[:-1], runs[1:]):
        if start - stop <= max_gap:
            out[stop:start] = True
    return out


def _window_freq(t, phase, sl: slice) -> float:
    """The mean frequency over ``sl``: the slope of a least-squares line through the unwrapped phase, / 2 pi."""
    return float(np.polyfit(t[sl], phase[sl], 1)[0] / (2.0 * np.pi))


def burst_metrics(
    x, band, env, phase, fs: float, f_c: float, eta: float, lo: int, hi: int, at_start: bool, at_end: bool
):
    """The six metrics of the burst that occupies samples [lo, hi) (see :mod:`squeal_delay.signals.timefreq`).

    ``band`` is the band-passed signal, ``env`` its smoothed Hilbert envelope (NaN where invalid), ``phase`` its
    unwrapped phase, ``eta`` the band's noise level; ``at_start``/``at_end`` say the burst was under way at the
    record's first or last valid sample.
    """
    from scipy import signal

    t = np.arange(len(x)) / fs
    values: dict = {}
    reasons: dict = {}
    seg = np.full(len(env), np.nan)
    seg[lo:hi] = env[lo:hi]
    a_max = float(np.nanmax(seg))
    a_b = float(np.nanmedian(seg[seg >= 0.7 * a_max]))
    min_len = int(round(0.005 * fs))
    details = {"center_freq_hz": f_c, "noise_floor": eta, "bounded_level": a_b}
    if not a_b > 0:
        for k in METRIC_KEYS:
            reasons[k] = "the event has no level"
        return TFMetrics(values, reasons, details)
    plateau_runs = _runs(_close_gaps(np.nan_to_num(seg) >= 0.8 * a_b, min_len))
    p0, p1 = max(plateau_runs, key=lambda r: r[1] - r[0])
    details["plateau_s"] = [float(t[p0]), float(t[p1 - 1])]
    tenth = max((p1 - p0) // 10, 1)
    change = float(np.nanmean(seg[p1 - tenth : p1]) / np.nanmean(seg[p0 : p0 + tenth]))
    if not (1 / 1.15 <= change <= 1.15):
        why = "no plateau: at its loudest the level is still " + ("rising" if change > 1 else "falling")
        if at_start and change < 1:
            why = "the record starts as the event fades: its plateau is not recorded"
        elif at_end and change > 1:
            why = "the record ends while the event grows: its plateau is not recorded"
        for k in ("f_bounded_hz", "drop_rel", "t_bounded_s", "asymmetry", "f_fade_hz"):
            reasons[k] = why
        if at_start and change < 1:
            reasons["f_grow_hz"] = "the record starts during the event: its growth is not recorded"
        else:
            values["f_grow_hz"] = _window_freq(t, phase, slice(p0, p1))
        return TFMetrics(values, reasons, details)
    mid = slice(p0 + (p1 - p0) // 10, p1 - (p1 - p0) // 10)
    values["f_bounded_hz"] = _window_freq(t, phase, mid)

    hi_level = 0.5 * a_b
    low = max(10.0 * eta, 0.05 * a_b)
    rising = [r for r in _runs((seg >= low) & (seg <= hi_level)) if r[1] <= p0 and r[1] - r[0] >= min_len]
    grow = rising[-1] if rising else None
    if grow is not None:
        g = slice(*grow)
        slope, intercept = np.polyfit(t[g], np.log(seg[g]), 1)
        if slope > 0:
            values["t_bounded_s"] = float((math.log(a_b) - intercept) / slope)
            values["f_grow_hz"] = _window_freq(t, phase, g)
            details["growth_rate_1_s"] = float(slope)
            details["growth_window_s"] = [float(t[g.start]), float(t[g.stop - 1])]
        else:
            grow = None
    if grow is None:
        why = (
            "the record starts during the event: its growth is not recorded"
            if at_start and p0 <= lo + min_len
            else "no growth: no stretch of at least 5 ms rising to half the bounded level from above the noise"
        )
        reasons["f_grow_hz"] = reasons["t_bounded_s"] = reasons["drop_rel"] = why
    else:
        values["drop_rel"] = (values["f_grow_hz"] - values["f_bounded_hz"]) / values["f_grow_hz"]

    fade_lo = max(10.0 * eta, 0.1 * a_b)
    falling = [r for r in _runs((seg >= fade_lo) & (seg <= hi_level)) if r[0] >= p1 and r[1] - r[0] >= min_len]
    if falling:
        fwin = slice(*falling[0])
        values["f_fade_hz"] = _window_freq(t, phase, fwin)
        details["fade_window_s"] = [float(t[fwin.start]), float(t[fwin.stop - 1])]
    elif at_end and p1 >= hi - min_len:
        reasons["f_fade_hz"] = "the record ends during the event: its fade is not recorded"
    else:
        reasons["f_fade_hz"] = "no fade: after the plateau the level does not spend 5 ms between 0.5x and 0.1x of it"

    # low-passed at 3.5 f_c (the waveform's harmonics kept, the broadband noise not); not at all where that
    # would reach Nyquist, since a cut just above the second harmonic would already bend it
    sos = butter_sos(4, float(3.5 * f_c), "lowpass", float(fs)) if 3.5 * f_c < 0.45 * fs else None
    k = np.nonzero((band[:-1] < 0) & (band[1:] >= 0))[0]
    k = k[(k >= mid.start) & (k < mid.stop)]
    quiet = np.nan_to_num(env, nan=np.inf) < max(3.0 * eta, 0.01 * a_b)
    if quiet.sum() >= int(0.05 * fs):  # the signal's rest level, where it does not squeal
        baseline = float(np.median(x[quiet]))
    elif len(k) >= 3:  # squealing throughout: over whole cycles both cosines average to zero
        baseline = float(np.mean(x[int(k[0]) : int(k[-1])]))
    else:
        baseline = float(np.median(x))
    if len(k) >= 3:
        pad = int(round(0.02 * fs))
        a, b = max(int(k[0]) - pad, 0), min(int(k[-1]) + pad, len(x))
        smooth = (signal.sosfiltfilt(sos, x[a:b]) if sos is not None else x[a:b]) - baseline
        # at a few samples a cycle the sampled peaks fall short of the waveform's, the sharper top more than the
        # bottom: band-limited interpolation to at least 64 samples a cycle first
        up = max(1, math.ceil(64 * f_c / fs))
        if up > 1:
            smooth = signal.resample_poly(smooth, up, 1)
        kk = (k - a) * up
        tops = [smooth[c:d].max() for c, d in zip(kk[:-1], kk[1:])]
        bottoms = [-smooth[c:d].min() for c, d in zip(kk[:-1], kk[1:])]
        values["asymmetry"] = float(np.median(tops) / np.median(bottoms))
    else:
        reasons["asymmetry"] = "the plateau holds fewer than three cycles"
    details["baseline"] = baseline
    return TFMetrics(values, reasons, details)


def default_hop_s(window_s: float) -> float:
    """The spectrogram hop for a window of ``window_s`` (s): 5 ms, or a tenth of a window shorter than 50 ms, so
    that a short record analysed with a short window still has frames enough to judge."""
    return min(DEFAULT_HOP_S, window_s / 10.0)


def squeal_events(
    x,
    sampling_rate_hz: float,
    window_s: float = 0.05,
    hop_s: float | None = None,
    threshold: float | None = None,
    prominence: float = DEFAULT_PROMINENCE,
    band_rel: float = 0.25,
) -> list[SquealEvent]:
    """Every squeal event of the record ``x`` sampled at ``sampling_rate_hz`` (Hz), in time order (module doc).

    ``threshold`` (the signal's unit) replaces the relative detection by an absolute amplitude, for a rig whose
    noise level is known. ``hop_s`` defaults to :func:`default_hop_s` of the window. A record with fewer than
    :data:`MIN_FRAMES` spectrogram frames is refused (an InputError naming ``window_s``): it cannot be judged.
    """
    if hop_s is None:
        hop_s = default_hop_s(window_s)
    from dataclasses import replace

    from scipy import signal
    from scipy.ndimage import uniform_filter1d

    x = np.asarray(x, dtype=float)
    scale = _power_of_two_scale(x)  # a signal near the floating-point limits, squared, would over- or underflow
    if scale != 1.0:
        found = squeal_events(
            x / scale,
            sampling_rate_hz,
            window_s,
            hop_s,
            None if threshold is None else threshold / scale,
            prominence,
            band_rel,
        )
        out = []
        for e in found:
            details = {
                k: (v * scale if k in ("noise_floor", "bounded_level", "baseline") else v)
                for k, v in e.metrics.details.items()
            }
            metrics = TFMetrics(e.metrics.values, e.metrics.reasons, details)
            out.append(replace(e, peak_level=e.peak_level * scale, metrics=metrics))
        return out
    fs = float(sampling_rate_hz)
    check_window(len(x), fs, window_s)  # a window the rate cannot fill: a time column in ms?
    n_window, n_hop = int(round(window_s * fs)), max(int(round(hop_s * fs)), 1)
    frames = 1 + (len(x) - n_window) // n_hop
    if frames < MIN_FRAMES:
        raise InputError(
            f"a {len(x) / fs:.6g} s record holds {frames} spectrogram frames of {window_s:g} s every {hop_s:g} s, "
            f"fewer than the {MIN_FRAMES} needed to tell a tone from noise: give a longer record or a shorter "
            f"window (at most {(len(x) / fs) / (1 + (MIN_FRAMES - 1) / 10):.3g} s)",
            parameter="window_s",
        )
    f_lo, f_hi = max(MIN_FREQUENCY_HZ, 5.0 / window_s), 0.45 * fs
    if not f_lo < f_hi:
        raise InputError(
            f"a sampling rate of {fs:g} Hz cannot show squeal: the search runs from {f_lo:g} Hz to 0.45 times the "
            "rate (is the rate right? a time column in ms rather than s gives a rate 1000 times too low)",
            parameter="sampling_rate_hz",
        )
    # high-passed at half the lowest frequency searched (4th-order Butterworth, both ways): trends and slow
    # vibration leak through a window into every bin and would stand out of the noise like a tone
    sos = butter_sos(4, float(0.5 * MIN_FREQUENCY_HZ), "highpass", float(fs))
    track = ridge_track(signal.sosfiltfilt(sos, x), fs, window_s, hop_s, f_lo, f_hi, zero_pad=2)
    f_ridge, p_ridge = track.f_hz, track.power
    floor_psd = float(np.median(track.band_median))
    enbw_hz = 1.5 / window_s  # Hann window: a tone of amplitude a has peak density a^2 / 2 / ENBW
    if threshold is not None:
        tonal = np.sqrt(2.0 * p_ridge * enbw_hz) >= threshold
    else:
        top = float(np.max(p_ridge)) if len(p_ridge) else 0.0
        # and the tone must hold at least 1e-8 of the record's power (-80 dB): a noise-free record's leakage from
        # below the band is not a squeal
        total = float(np.var(x))
        tonal = (p_ridge >= prominence * floor_psd) & (p_ridge >= 1e-8 * top) & (p_ridge * enbw_hz >= 1e-8 * total)
    tonal = _close_gaps(tonal, 2) & (p_ridge > 0)
    candidates = []
    for a, b in _runs(tonal):
        start = a
        for j in range(a + 1, b):  # a jump of the ridge frequency starts a new candidate
            if abs(f_ridge[j] - f_ridge[j - 1]) > 0.1 * f_ridge[j - 1]:
                candidates.append((start, j))
                start = j
        candidates.append((start, b))
    candidates = [(a, b) for a, b in candidates if b - a >= 2]

    t = np.arange(len(x)) / fs
    # a window under 50 ms shortens the time scales with it: the edges the band-pass leaves out, the shortest event
    # and the envelope's averaging (at 50 ms and over they are 5, 20 and 10 ms, the default spectrogram's)
    short = min(1.0, window_s / 0.05)
    edge = int(round(0.005 * short * fs))
    half = int(round(0.5 * window_s * fs))
    bands: dict = {}

    def band_of(f_c: float):
        """The band-passed signal around f_c, its smoothed envelope, analytic signal and noise level (the last band
        is kept: each holds five copies of the record, so a long record with many bands would not fit). The
        unwrapped phase is taken of the analytic signal only for the events kept: the peeling below looks at
        hundreds of bands in a long noisy record, and needs only their envelopes."""
        if f_c not in bands:
            bands.clear()
            lo_hz, hi_hz = f_c * (1 - band_rel), min(f_c * (1 + band_rel), 0.49 * fs)
            band = bandpass(x, fs, lo_hz, hi_hz)
            analytic = signal.hilbert(band)
            env = uniform_filter1d(np.abs(analytic), max(int(round(2.0 * fs / f_c)), 1), mode="nearest")
            env[:edge] = env[len(env) - edge :] = np.nan
            eta = math.sqrt(math.pi / 2 * (hi_hz - lo_hz) * floor_psd / math.log(2.0))
            # the extent is read off the envelope averaged over 10 ms: noise at the crossing would move it
            valid = np.isfinite(env)
            width = max(int(round(0.01 * short * fs)), 1)
            total = uniform_filter1d(np.where(valid, env, 0.0), width, mode="nearest")
            count = uniform_filter1d(valid.astype(float), width, mode="nearest")
            with np.errstate(invalid="ignore", divide="ignore"):
                slow = np.where(valid, total / count, np.nan)  # the average over the valid samples only
            bands[f_c] = (band, env, analytic, eta, slow)
        return bands[f_c]

    found = []
    for a, b in candidates:
        # peel: the loudest event of the candidate first, then the loudest of the frames its extent leaves, ...
        left = np.zeros(len(p_ridge), dtype=bool)
        left[a:b] = True
        while True:
            runs = [(c, d) for c, d in _runs(left) if d - c >= 2]
            if not runs:
                break
            c, d = max(runs, key=lambda r: np.max(p_ridge[r[0] : r[1]]))
            frames = np.arange(c, d)
            j = c + int(np.argmax(p_ridge[c:d]))
            same = frames[np.abs(f_ridge[frames] - f_ridge[j]) <= 0.1 * f_ridge[j]]
            loud = same[p_ridge[same] >= 0.25 * p_ridge[j]]
            f_c = float(np.median(f_ridge[loud]))
            _, env, _, eta, slow = band_of(f_c)
            i0 = max(int(round(track.t_s[c] * fs)) - half, edge)
            i1 = min(int(round(track.t_s[d - 1] * fs)) + half, len(x) - edge)
            left[c:d] = False
            if i1 <= i0 or not np.isfinite(env[i0:i1]).any():
                continue
            k_pk = i0 + int(np.nanargmax(env[i0:i1]))
            a_pk = float(env[k_pk])
            near = env[i0:i1]
            a_ref = float(np.nanmedian(near[near >= 0.7 * a_pk]))  # the bounded level, less biased than the peak
            relative = max(EXTENT_LEVEL * a_ref, 3.0 * eta)
            level = relative if threshold is None else max(relative, threshold)
            below = np.nan_to_num(slow, nan=-np.inf) < level
            before = np.flatnonzero(below[edge:k_pk])
            after = np.flatnonzero(below[k_pk : len(x) - edge])
            lo = edge + int(before[-1]) + 1 if len(before) else edge
            hi = k_pk + int(after[0]) if len(after) else len(x) - edge
            # shorter, or never rising 10 dB over where it starts: a noise peak on a fading tail, not a squeal
            if hi - lo >= MIN_EVENT_S * short * fs and a_pk >= RISE * relative:
                found.append([lo, hi, k_pk, a_pk, f_c])
            # the frames this extent covers are done; what is left of the candidate is looked at again
            covered = (track.t_s >= t[lo] - 0.5 * window_s) & (track.t_s <= t[hi - 1] + 0.5 * window_s)
            left[c:d] = ~covered[c:d]
            left[j] = False

    found.sort(key=lambda e: e[0])
    merged: list = []
    for e in found:  # overlapping extents at the same frequency are one event, the louder's (a tail is not one)
        same = [k for k, m in enumerate(merged) if e[0] < m[1] and m[0] < e[1] and abs(e[4] - m[4]) <= 0.1 * m[4]]
        if not same:
            merged.append(e)
        elif e[3] > merged[same[0]][3]:
            merged[same[0]] = e
    merged.sort(key=lambda e: e[0])

    events = []
    for lo, hi, _, a_pk, f_c in merged:
        band, env, analytic, eta, _ = band_of(f_c)
        phase = np.unwrap(np.angle(analytic))
        at_start, at_end = lo <= edge, hi >= len(x) - edge
        metrics = burst_metrics(x, band, env, phase, fs, f_c, eta, lo, hi, at_start, at_end)
        start_s = float(t[0]) if at_start else float(t[lo])  # under way at the record's first or last sample
        end_s = float(t[-1]) if at_end else float(t[hi - 1])
        events.append(SquealEvent(start_s, end_s, a_pk, f_c, at_start, at_end, metrics))
    return events


def tf_metrics(
    x, sampling_rate_hz: float, window_s: float = 0.05, hop_s: float | None = None, threshold: float | None = None
) -> TFMetrics:
    """The time-frequency metrics of the loudest squeal event of ``x`` sampled at ``sampling_rate_hz`` (Hz).

    The events and their metrics are :func:`squeal_events`'s; ``details`` adds the event's
    extent and the number of events. A record without an event has every metric None, with the reason.
    """
    return loudest_metrics(squeal_events(x, sampling_rate_hz, window_s, hop_s, threshold), threshold)


def loudest_metrics(events, threshold: float | None = None) -> TFMetrics:
    """The metrics of the loudest of ``events`` (:func:`squeal_events`), with its extent and
    the event count in ``details``; every metric None, with the reason, if there is none."""
    if not events:
        why = (
            "no squeal event: no tonal component 20 dB over the broadband noise"
            if threshold is None
            else f"no squeal event: no tonal component reaches the threshold {threshold:g}"
        )
        return TFMetrics({}, {k: why for k in METRIC_KEYS}, {"events": 0})
    loudest = max(events, key=lambda e: e.peak_level)
    m = loudest.metrics
    details = dict(
        m.details, events=len(events), event_s=[loudest.start_s, loudest.end_s], peak_level=loudest.peak_level
    )
    return TFMetrics(m.values, m.reasons, details)
