"""Figures of a noise test (SAE J2521, beyond the paper): the noise matrix, each application as a point of its
dominant tone's frequency against its LAFmax, and the occurrence by one-third-octave band."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from squeal_delay.plotting.style import STYLE, plain

__all__ = ["plot_noise_matrix", "plot_occurrence"]

#: How each class is drawn: colour and marker.
_CLASS_STYLE = {
    "squeal": ("C3", "o"),
    "low_frequency": ("C1", "s"),
    "high_frequency": ("C4", "^"),
    "broadband": ("0.5", "x"),
    "quiet": ("C0", "."),
}


_R10 = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)


def _nominal(centre_hz: float) -> str:
    """The nominal name of a one-third-octave band by its exact base-10 centre (IEC 61260-1): 3162 Hz is 3.15k."""
    import math

    k = round(10 * math.log10(centre_hz / 1000.0))
    value = _R10[k % 10] * 10.0 ** (k // 10) * 1000.0
    return f"{value / 1000:g}k" if value >= 1000 else f"{value:g}"


def plot_noise_matrix(
    applications: list[dict], occurrence: list[dict], threshold_dBA: float, band_hz, title: str, modes=None
):
    """(a) The noise matrix: each application with a dominant tone at its frequency and LAFmax, by class, with the
    threshold and the squeal band; applications without a tone at the left edge; ``modes`` (name: onset frequency,
    Hz) as dotted lines. (b) The occurrence of squeal by
    one-third-octave band, % of all applications. ``applications`` and ``occurrence`` are the rows of
    :func:`squeal_delay.signals.noise.Application.row` and :func:`squeal_delay.signals.noise.occurrence_table`."""
    import numpy as np

    with plt.rc_context(STYLE):
        fig, (ax, bars) = plt.subplots(2, 1, figsize=(7.0, 6.5), gridspec_kw={"height_ratios": [3, 2]})
        lo, hi = band_hz
        ax.axvspan(lo, hi, color="C3", alpha=0.06, lw=0, label=f"squeal band {lo:g}-{hi:g} Hz")
        ax.axhline(threshold_dBA, color="k", lw=0.8, ls="--", label=f"threshold {threshold_dBA:g} dB(A)")
        toned = [a for a in applications if a["freq_hz"] not in (None, "")]
        left = min([float(a["freq_hz"]) for a in toned] + [lo]) / 1.5
        for klass, (color, marker) in _CLASS_STYLE.items():
            chosen = [a for a in applications if a["class"] == klass]
            if not chosen:
                continue
            f = [float(a["freq_hz"]) if a["freq_hz"] not in (None, "") else left for a in chosen]
            level = [float(a["peak_level_dBA"]) for a in chosen]
            ax.scatter(f, level, c=color, marker=marker, s=18, label=f"{klass} ({len(chosen)})")
        for k, (name, f) in enumerate(sorted((modes or {}).items(), key=lambda item: item[1])):
            ax.axvline(f, color="C2", lw=0.7, ls=":", label="predicted onset frequencies" if k == 0 else None)
            ax.annotate(plain(name), (f, 1.0), xycoords=("data", "axes fraction"), rotation=90, va="top", ha="right",
                        fontsize=6, color="C2")  # fmt: skip
        ax.set_xscale("log")
        ax.set_xlabel("dominant tone (Hz; no tone: at the left edge)")
        ax.set_ylabel("LAFmax (dB(A) re 20 uPa)")
        ax.set_title(plain(title))
        ax.legend(loc="best", fontsize=7)
        bands = [r for r in occurrence if r["scope"] == "third_octave_hz"]
        centres = [float(np.sqrt(float(r["low"]) * float(r["high"]))) for r in bands]
        values = [float(r["occurrence_percent"] or 0.0) for r in bands]
        bars.bar(range(len(bands)), values, color="C3")
        bars.set_xticks(range(len(bands)), [_nominal(c) for c in centres], rotation=45, fontsize=7)
        bars.set_xlabel("one-third-octave band (Hz)")
        bars.set_ylabel("squeal occurrence (% of applications)")
        overall = next((r for r in occurrence if r["scope"] == "overall"), None)
        if overall is not None and overall["occurrence_percent"] not in (None, ""):
            bars.set_title(
                f"overall occurrence {float(overall['occurrence_percent']):.1f}% of "
                f"{overall['applications']} applications",
                fontsize=9,
            )
        fig.tight_layout()
    return fig


def plot_occurrence(occurrence: list[dict], title: str):
    """The occurrence of squeal, % of the applications in each group: by recording (a section of the test) and by
    bin of each condition of :func:`squeal_delay.campaign.noise_test.campaign_occurrence`'s table, each bar
    labelled with its squeals and applications."""
    groups = [("recording", "by recording")] + [
        (c, f"by {c}") for c in ("pressure", "speed", "temperature") if any(r["scope"] == c for r in occurrence)
    ]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(groups), 1, figsize=(7.0, 1.9 * len(groups) + 0.6), squeeze=False)
        for ax, (scope, heading) in zip(axes[:, 0], groups):
            rows = [r for r in occurrence if r["scope"] == scope]
            if scope == "recording":
                names = [plain(r["name"]) for r in rows]
            else:
                unit = plain(rows[0]["unit"]) if rows else ""
                names = [f"{r['low']:.4g}-{r['high']:.4g} {unit}".strip() for r in rows]
            values = [r["occurrence_percent"] or 0.0 for r in rows]
            ax.bar(range(len(rows)), values, color="C3")
            for k, r in enumerate(rows):
                ax.annotate(f"{r['squeals']}/{r['applications']}", (k, values[k]), ha="center", va="bottom", fontsize=7)
            ax.set_xticks(range(len(rows)), names, fontsize=7)
            ax.set_ylim(0, max([100.0 * 1.15] + [v * 1.15 for v in values]))
            ax.set_ylabel("squeal (%)")
            ax.set_title(heading, fontsize=9)
        overall = next((r for r in occurrence if r["scope"] == "overall"), None)
        if overall is not None:
            share = (
                "no application" if overall["occurrence_percent"] is None else f"{overall['occurrence_percent']:.1f}%"
            )
            fig.suptitle(plain(f"{title}: {share} of {overall['applications']} applications"), fontsize=10)
        fig.tight_layout()
    return fig
