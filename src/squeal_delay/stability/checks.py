"""Cross-checks of the direct method (stability.py) against the spectral roots (spectrum.py)."""

from __future__ import annotations

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.mode import ModeParameters
from squeal_delay.stability.direct import analyse
from squeal_delay.stability.spectrum import roots_right_of

__all__ = ["SCAN_COLUMNS", "stability_scan"]

#: Columns of :func:`stability_scan`'s rows.
SCAN_COLUMNS = (
    "delay_s",
    "unstable_count_direct",
    "unstable_count_spectral",
    "counts_agree",
    "rightmost_real_1_s",
    "rightmost_freq_hz",
    "max_residual",
    "distance_to_crossing_s",
)


def stability_scan(mode: ModeParameters, tau_max_s: float, points: int, progress=None) -> list[dict]:
    """Count the roots in Re s > 0 at ``points`` delays evenly spaced on [0, tau_max_s], two ways.

    ``unstable_count_direct`` comes from the crossing table of the direct method (Sec. 2.2),
    ``unstable_count_spectral`` from the collocation roots refined by Newton; the rightmost refined
    root (growth rate, 1/s, and frequency, Hz) and the largest relative residual are reported too, as is
    the distance from each delay to the nearest crossing (where a count is most fragile).
    ``progress``, if given, wraps the iteration over delays (e.g. ``tqdm.tqdm``) to report progress.
    """
    if points < 2:
        raise InputError(f"points must be >= 2, got {points}", parameter="points")
    analysis = analyse(mode, tau_max_s)
    delays = np.linspace(0.0, tau_max_s, points)
    crossing_delays = np.array([c.delay_s for c in analysis.crossings] or [np.inf])
    direct = analysis.unstable_count(delays)
    rows = []
    pairs = zip(delays, direct)
    for tau, count in progress(pairs, total=points) if progress else pairs:
        roots = roots_right_of(mode, float(tau), 0.0)
        spectral = sum(r.real > 0.0 for r in roots)
        rows.append(
            {
                "delay_s": float(tau),
                "unstable_count_direct": int(count),
                "unstable_count_spectral": spectral,
                "counts_agree": bool(spectral == count),
                "rightmost_real_1_s": roots[0].real,
                "rightmost_freq_hz": roots[0].freq_hz,
                "max_residual": max(r.residual for r in roots),
                "distance_to_crossing_s": float(np.min(np.abs(crossing_delays - tau))),
            }
        )
    return rows
