"""``stability``, ``roots`` and ``propensity``: the direct method's table, the rightmost roots, a mode sheet ranked
(paper Sec. 2.2, 3.1).
"""

from __future__ import annotations

import math
import sys

from squeal_delay.cli.options import OPTIONS, blame, mode_of
from squeal_delay.errors import InputError, ModeSheetError, UsageError
from squeal_delay.io import csv_text, json_text
from squeal_delay.stability.direct import REGIMES, analyse
from squeal_delay.stability.tables import (
    ROOT_COLUMNS,
    STABILITY_COLUMNS,
    root_rows,
    stability_rows,
    stability_summary,
    text_table,
)


def run_stability(args) -> str:
    try:
        analysis = analyse(mode_of(args), args.tau_max_s)
    except InputError as err:
        raise blame(err, OPTIONS, "--tau-max-s") from None
    rows = stability_rows(analysis)
    if args.format == "csv":
        return csv_text(STABILITY_COLUMNS, rows)
    if args.format == "json":
        return json_text(stability_summary(analysis))
    mode = analysis.mode
    lines = [
        f"Mode: f_n = {mode.natural_frequency_hz:g} Hz (omega_n = {mode.natural_frequency_rad_s:.10g} rad/s), "
        f"zeta = {mode.damping_ratio:g} (n = {mode.damping_rate_1_s:.10g} 1/s), k_n = {mode.coupling_per_s2:g} 1/s^2",
        f"Regime: {REGIMES[analysis.regime]}",
    ]
    for f in analysis.frequencies:
        lines.append(
            f"Crossing frequency: omega = {f.omega_rad_s:.12g} rad/s ({f.freq_hz:.8g} Hz), "
            f"T = {f.rekasius_T_s:.9g} s, RT = {f.root_tendency:+d}"
        )
    lines.append(
        f"Unstable roots at tau = 0: {analysis.unstable_at_zero_delay}"
        + (
            f" (just after tau = 0: {analysis.unstable_after_zero_delay})"
            if analysis.unstable_after_zero_delay != analysis.unstable_at_zero_delay
            else ""
        )
    )
    lines.append("")
    if rows:
        formats = {
            "tau_s": lambda v: f"{v:.9g}",
            "omega_rad_s": lambda v: f"{v:.10g}",
            "freq_hz": lambda v: f"{v:.8g}",
            "rekasius_T": lambda v: f"{v:.6g}",
            "root_tendency": lambda v: f"{v:+d}",
            "unstable_before": str,
            "unstable_after": str,
        }
        lines.append(text_table(STABILITY_COLUMNS, rows, formats).rstrip("\n"))
    else:
        lines.append(f"No crossing for 0 < tau <= {args.tau_max_s:g} s.")
    lines += ["", analysis.describe_intervals()]
    lines += [f"Note: {n}" for n in analysis.notes]
    return "\n".join(lines) + "\n"


def report_collocation(order: int) -> None:
    """Say on stderr when a collocation is large enough to take a noticeable time (about N >= 400)."""
    if order >= 400:
        print(
            f"solving a {2 * (order + 1)}-square collocation eigenproblem (N = {order}) ...",
            file=sys.stderr,
            flush=True,
        )


def run_roots(args) -> str:
    from squeal_delay.stability.spectrum import rightmost_roots

    mode = mode_of(args)
    try:
        roots = rightmost_roots(mode, args.delay_s, args.count, progress=report_collocation)
    except InputError as err:
        raise blame(err, OPTIONS | {"count": "--count"}, "--delay-s") from None
    rows = root_rows(roots)
    if args.format == "csv":
        return csv_text(ROOT_COLUMNS, rows)
    if args.format == "json":
        return json_text(
            {
                "mode": {
                    "natural_frequency_hz": mode.natural_frequency_hz,
                    "damping_ratio": mode.damping_ratio,
                    "coupling_per_s2": mode.coupling_per_s2,
                },
                "delay_s": args.delay_s,
                "roots": rows,
            }
        )
    formats = {
        "real": lambda v: f"{v:.10g}",
        "imag": lambda v: f"{v:.12g}",
        "freq_hz": lambda v: f"{v:.10g}",
        "residual": lambda v: f"{v:.1e}",
    }
    head = (
        f"{len(rows)} rightmost roots at tau = {args.delay_s:g} s "
        "(real, 1/s; imag, rad/s; residual relative to the size of the terms of Eq. (2))\n"
    )
    unstable = sum(1 for r in roots if r.real > 0)
    return head + text_table(ROOT_COLUMNS, rows, formats) + f"Roots listed with Re s > 0: {unstable}\n"


def run_propensity(args) -> str:
    from squeal_delay.stability.modesheet import (
        PROPENSITY_COLUMNS,
        propensity_ranking,
        propensity_table,
        read_mode_sheet,
    )
    from squeal_delay.stability.tables import rows_from_columns

    try:
        sheet = read_mode_sheet(args.sheet)
    except ModeSheetError as err:
        raise UsageError("SHEET.tsv", str(err)) from None
    table = propensity_table(sheet)
    rows = rows_from_columns(table)
    if args.format == "csv":
        return csv_text(PROPENSITY_COLUMNS, rows)
    if args.format == "json":
        return json_text({"sheet": str(args.sheet), "modes": rows})
    rank = {int(i): k + 1 for k, i in enumerate(propensity_ranking(table))}
    for i, row in enumerate(rows):
        row["rank"] = rank[i]
    columns = ("rank", *(c for c in PROPENSITY_COLUMNS if c not in ("label", "unstable_at_zero_delay")))
    formats = {
        "rank": str,
        "mode": str,
        "regime": str,
        "natural_frequency_hz": lambda v: f"{v:g}",
        "damping_ratio": lambda v: f"{v:g}",
        "coupling_per_s2": lambda v: f"{v:g}",
        "min_delay_s": lambda v: "inf" if v == math.inf else f"{v:.8g}",
        "onset_freq_hz": lambda v: f"{v:.8g}",
    }
    ranked = sorted(rows, key=lambda r: r["rank"])
    shown = ranked[:200]
    head = f"{args.sheet}: {len(rows)} modes; rank 1 squeals first as the delay grows (min_delay_s = tau*)\n"
    tail = "" if len(shown) == len(rows) else f"(the 200 first by tau* of {len(rows)}; --format csv gives all)\n"
    return head + text_table(columns, shown, formats) + tail
