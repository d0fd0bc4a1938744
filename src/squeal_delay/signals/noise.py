"""Squeal as brake test labs count it (SAE J2521): brake applications in a record, each judged by its A-weighted
Fast level and its dominant tone, and the occurrence over a test.

- **Applications** (:func:`application_spans`): where a trigger channel (brake pressure, speed) stays above a
  level, spans closer than a hold-off merged and spans shorter than a minimum dropped; without a trigger the
  whole record is one application.
- **Judgement** (:func:`judge_application`): the application's LAFmax (:mod:`squeal_delay.signals.levels`) and
  the time it is reached; around that time (:attr:`NoiseCriteria.window_s`) the spectrum's tones
  (:mod:`squeal_delay.signals.tonality`), the dominant tone being the prominent one of the largest A-weighted
  power. The classes:

  ======================= =================================================================================
  ``squeal``              LAFmax >= the threshold, the dominant tone inside the squeal band
  ``low_frequency``       LAFmax >= the threshold, the dominant tone below the band (moan, groan)
  ``high_frequency``      LAFmax >= the threshold, the dominant tone above the band
  ``broadband``           LAFmax >= the threshold, no prominent tone (wire brush, speech, impacts, wind)
  ``quiet``               LAFmax below the threshold
  ======================= =================================================================================

  The defaults are SAE J2521's: 70 dB(A), and a band of 1.25-16 kHz for a full suspension corner or axle
  (2-16 kHz for a brake tested without one: ``rig="no_corner"``).
- **Occurrence** (:func:`occurrence_percent`): the percentage of applications that squeal; by one-third-octave
  band and by bins of the test's conditions (:func:`occurrence_table`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.signals.levels import P_REF_PA, FastLevelMeter, a_weighting_db
from squeal_delay.signals.streams import ChannelStream
from squeal_delay.signals.tonality import tones

__all__ = [
    "APPLICATION_COLUMNS",
    "CLASSES",
    "SQUEAL_BANDS_HZ",
    "Application",
    "NoiseCriteria",
    "application_spans",
    "OCCURRENCE_COLUMNS",
    "judge_application",
    "judge_span",
    "noise_test",
    "occurrence_percent",
    "occurrence_table",
    "third_octave_bands",
]

#: SAE J2521's squeal bands, Hz, by rig: with a full suspension corner or axle, and without one.
SQUEAL_BANDS_HZ = {"corner": (1250.0, 16000.0), "no_corner": (2000.0, 16000.0)}

#: The classes of an application (module doc).
CLASSES = ("squeal", "low_frequency", "high_frequency", "broadband", "quiet")

#: The columns of an application's row (``squeal-delay noise --format csv``).
APPLICATION_COLUMNS = (
    "application",
    "start_s",
    "end_s",
    "class",
    "squeal",
    "peak_level_dBA",
    "peak_time_s",
    "freq_hz",
    "tonality_dB",
    "tone_level_dBA",
)


@dataclass(frozen=True)
class NoiseCriteria:
    """What makes an application squeal (module doc): the threshold of LAFmax (dB(A)), the squeal band (Hz), and
    the window around the level's peak (s) whose spectrum gives the dominant tone."""

    threshold_dBA: float = 70.0
    band_hz: tuple[float, float] = SQUEAL_BANDS_HZ["corner"]
    window_s: float = 0.5

    def __post_init__(self):
        if not (math.isfinite(self.threshold_dBA) and -50.0 <= self.threshold_dBA <= 200.0):
            raise InputError(
                f"the threshold must be a level -50 .. 200 dB(A), got {self.threshold_dBA!r}", parameter="threshold_dBA"
            )
        lo, hi = self.band_hz
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            raise InputError(f"the squeal band must be 0 < low < high Hz, got {lo!r} .. {hi!r}", parameter="band_hz")
        if not (math.isfinite(self.window_s) and 0.05 <= self.window_s <= 10.0):
            raise InputError(f"the window must be 0.05 .. 10 s, got {self.window_s!r}", parameter="window_s")


@dataclass(frozen=True)
class Application:
    """One brake application judged (module doc): its span (s), class, LAFmax (dB(A)) and when it is reached,
    and the dominant tone's frequency (Hz), tone-to-noise ratio (dB) and A-weighted level (dB(A)); the tone's
    fields are None where no prominent tone is found; and the conditions (name, value at the start, mean over the
    application) of the record's condition channels (pressure, speed, temperature)."""

    index: int
    start_s: float
    end_s: float
    klass: str
    peak_level_dBA: float
    peak_time_s: float
    freq_hz: float | None
    tonality_dB: float | None
    tone_level_dBA: float | None
    conditions: tuple[tuple[str, float, float], ...] = ()

    @property
    def squeal(self) -> bool:
        return self.klass == "squeal"

    def row(self) -> dict:
        return {
            "application": self.index,
            "start_s": self.start_s,
            "end_s": self.end_s,
            "class": self.klass,
            "squeal": self.squeal,
            "peak_level_dBA": self.peak_level_dBA,
            "peak_time_s": self.peak_time_s,
            "freq_hz": self.freq_hz,
            "tonality_dB": self.tonality_dB,
            "tone_level_dBA": self.tone_level_dBA,
        } | {
            f"{name}_{what}": value
            for name, start, mean in self.conditions
            for what, value in (("at_start", start), ("mean", mean))
        }


def application_spans(
    trigger, rate_hz: float, above: float, min_length_s: float = 0.5, hold_off_s: float = 0.5
) -> list[tuple[int, int]]:
    """The applications of a record, as sample spans [start, end): where ``trigger`` (an array, or a
    :class:`ChannelStream` read a block at a time) exceeds ``above``, spans separated by less than ``hold_off_s``
    merged, then spans shorter than ``min_length_s`` dropped."""
    blocks = trigger.blocks() if isinstance(trigger, ChannelStream) else [np.asarray(trigger, dtype=float)]
    spans: list[list[int]] = []
    offset, was_on = 0, False
    for block in blocks:
        on = block > above
        change = np.flatnonzero(np.diff(np.concatenate([[was_on], on]).astype(np.int8)))
        for i in change:
            if on[i]:  # rises at sample offset + i
                spans.append([offset + int(i), -1])
            else:
                spans[-1][1] = offset + int(i)
        if len(on):
            was_on = bool(on[-1])
        offset += len(block)
    if spans and spans[-1][1] < 0:
        spans[-1][1] = offset
    if not spans:
        return []
    gap = hold_off_s * rate_hz
    merged = [spans[0]]
    for a, b in spans[1:]:
        if a - merged[-1][1] < gap:
            merged[-1][1] = b
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged if (b - a) >= min_length_s * rate_hz]


def judge_application(
    pressure_pa, rate_hz: float, criteria: NoiseCriteria, index: int = 1, offset_s: float = 0.0
) -> Application:
    """One application's class, level and dominant tone (module doc); ``pressure_pa`` is its sound pressure in
    Pa, ``offset_s`` the time of its first sample in the record."""
    x = ChannelStream.of_array(pressure_pa, rate_hz)
    return judge_span(x, 0, x.length, criteria, index, offset_s=offset_s)


def judge_span(
    stream: ChannelStream, start: int, stop: int, criteria: NoiseCriteria, index: int = 1, to_pa=None, offset_s=None
) -> Application:
    """The application of samples ``start`` to ``stop`` of ``stream`` judged (module doc), read a block at a time:
    its LAFmax, then the spectrum of the window around it. ``to_pa`` turns the stream's numbers into Pa (None:
    they are)."""
    rate_hz = stream.rate_hz
    convert = to_pa or (lambda v: v)
    meter = FastLevelMeter(rate_hz)
    for block in stream.blocks(start, stop):
        meter.push(convert(block))
    level = meter.finish()
    peak = level.max_dB
    half = int(criteria.window_s * rate_hz / 2)
    centre = start + int(round(level.max_time_s * rate_hz))
    begin = max(min(centre - half, stop - 2 * half), start)
    window = convert(stream.read(begin, min(begin + 2 * half, stop)))
    best = None
    for tone in tones(window, rate_hz):
        if not tone.prominent:
            continue
        weighted = tone.power * 10.0 ** (float(a_weighting_db(tone.freq_hz)) / 10.0)
        if best is None or weighted > best[1]:
            best = (tone, weighted)
    if peak < criteria.threshold_dBA:
        klass = "quiet"
    elif best is None:
        klass = "broadband"
    else:
        lo, hi = criteria.band_hz
        f = best[0].freq_hz
        klass = "squeal" if lo <= f <= hi else ("low_frequency" if f < lo else "high_frequency")
    tone, weighted = best if best is not None else (None, None)
    t0 = start / rate_hz if offset_s is None else offset_s
    return Application(
        index,
        t0,
        t0 + (stop - start) / rate_hz,
        klass,
        peak,
        t0 + level.max_time_s,
        None if tone is None else tone.freq_hz,
        None if tone is None else tone.tnr_dB,
        None if tone is None else 10.0 * math.log10(weighted / P_REF_PA**2),
    )


def occurrence_percent(applications) -> float | None:
    """The percentage of ``applications`` that squeal (None for none)."""
    applications = list(applications)
    if not applications:
        return None
    return 100.0 * sum(a.squeal for a in applications) / len(applications)


def noise_test(
    pressure_pa,
    rate_hz: float,
    criteria: NoiseCriteria = NoiseCriteria(),
    trigger=None,
    trigger_above: float | None = None,
    min_length_s: float = 0.5,
    hold_off_s: float = 0.5,
    conditions: dict | None = None,
    to_pa=None,
) -> list[Application]:
    """Every application of a record judged: the spans of ``trigger`` above ``trigger_above``
    (:func:`application_spans`), or the whole record without a trigger; ``conditions`` maps a name to a channel of
    the record's clock (pressure, speed, temperature), read at each application's start and averaged over it.

    The sound, the trigger and the conditions are arrays, or :class:`ChannelStream` read a block at a time (a long
    record in bounded memory); ``to_pa`` turns the sound's numbers into Pa (None: they are)."""
    sound = pressure_pa if isinstance(pressure_pa, ChannelStream) else ChannelStream.of_array(pressure_pa, rate_hz)
    if sound.length < criteria.window_s * rate_hz:
        raise InputError(
            f"the record lasts {sound.length / rate_hz:.4g} s, shorter than the {criteria.window_s:g} s whose spectrum "
            "judges a tone (at 4 Hz resolution)",
            parameter="duration",
        )
    if trigger is not None and min_length_s < criteria.window_s:
        raise InputError(
            f"the minimum length of an application must be at least the {criteria.window_s:g} s whose spectrum "
            f"judges a tone, got {min_length_s:g} s",
            parameter="min_length_s",
        )
    channels = {
        name: v if isinstance(v, ChannelStream) else ChannelStream.of_array(v, rate_hz, name)
        for name, v in {"trigger": trigger, **(conditions or {})}.items()
        if v is not None
    }
    for name, channel in channels.items():
        if channel.length != sound.length:
            raise InputError(
                f"the {name if name == 'trigger' else f'condition channel {name!r}'} has {channel.length} samples and "
                f"the sound {sound.length}: they must share one clock",
                parameter="trigger" if name == "trigger" else "conditions",
            )
    if trigger is None:
        spans = [(0, sound.length)]
    else:
        spans = application_spans(channels["trigger"], rate_hz, trigger_above, min_length_s, hold_off_s)
    out = []
    for i, (a, b) in enumerate(spans, start=1):
        judged = judge_span(sound, a, b, criteria, index=i, to_pa=to_pa)
        read = []
        for name in conditions or {}:
            channel = channels[name]
            total = sum(float(np.sum(block)) for block in channel.blocks(a, b))
            read.append((name, float(channel.read(a, a + 1)[0]), total / (b - a)))
        out.append(dataclasses.replace(judged, conditions=tuple(read)))
    return out


#: The columns of an occurrence table (:func:`occurrence_table`).
OCCURRENCE_COLUMNS = ("scope", "low", "high", "applications", "squeals", "occurrence_percent")


def third_octave_bands(low_hz: float, high_hz: float) -> list[tuple[float, float, float]]:
    """The one-third-octave bands (IEC 61260-1, base 10) whose centres lie in [low_hz, high_hz]: (lower edge, centre,
    upper edge) in Hz, the centres 1000 * 10^(k/10) and the edges a twentieth of a decade either side."""
    k = np.arange(math.floor(10 * math.log10(low_hz / 1000.0)) - 1, math.ceil(10 * math.log10(high_hz / 1000.0)) + 2)
    centres = 1000.0 * 10.0 ** (k / 10.0)
    keep = (centres >= low_hz * 10**-0.05) & (centres <= high_hz * 10**0.05)
    return [(float(c * 10**-0.05), float(c), float(c * 10**0.05)) for c in centres[keep]]


def occurrence_table(applications, band_hz: tuple[float, float], condition_bins: dict | None = None) -> list[dict]:
    """Occurrence as a noise matrix summarizes it: overall; per one-third-octave band of the squeal band (the
    squeals whose dominant tone lies in the band, as a percentage of all applications); and per bin of each
    condition (``condition_bins`` maps a condition's name to its bin edges; the applications whose mean condition
    lies in a bin, and the percentage of them that squeal). Rows of :data:`OCCURRENCE_COLUMNS`."""
    applications = list(applications)
    total = len(applications)
    squeals = [a for a in applications if a.squeal]
    rows = [
        {
            "scope": "overall",
            "low": "",
            "high": "",
            "applications": total,
            "squeals": len(squeals),
            "occurrence_percent": occurrence_percent(applications),
        }
    ]
    for lo, _, hi in third_octave_bands(*band_hz):
        inside = [a for a in squeals if lo <= a.freq_hz < hi]
        rows.append(
            {
                "scope": "third_octave_hz",
                "low": lo,
                "high": hi,
                "applications": total,
                "squeals": len(inside),
                "occurrence_percent": 100.0 * len(inside) / total if total else None,
            }
        )
    for name, edges in (condition_bins or {}).items():
        means = {a.index: dict((n, m) for n, _, m in a.conditions).get(name) for a in applications}
        if any(v is None for v in means.values()):
            raise InputError(f"no condition {name!r} in the applications", parameter="condition_bins")
        for lo, hi in zip(edges[:-1], edges[1:]):
            inside = [a for a in applications if lo <= means[a.index] < hi]
            rows.append(
                {
                    "scope": name,
                    "low": float(lo),
                    "high": float(hi),
                    "applications": len(inside),
                    "squeals": sum(a.squeal for a in inside),
                    "occurrence_percent": occurrence_percent(inside),
                }
            )
    return rows
