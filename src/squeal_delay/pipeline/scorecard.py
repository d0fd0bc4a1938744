"""The reproduction scorecard: every checkable claim of the paper against the pipeline's results.

Claims are transcribed in ``data/paper/claims.csv`` (id, location, claim, the paper's value, the evaluator
that decides it, and the report section that shows it). Each evaluator reads the computed results and
returns the computed value, a status and, unless reproduced, the reason. No status is typed by hand.

Statuses: ``reproduced``; ``reproduced within printed precision`` (the printed digits are the computed value
cut rather than rounded, or agree only to the digits printed); ``differs``; and, when the configured mode is not
the paper's example mode (Sec. 3.1), ``not applicable (the configured mode is not the paper's)`` for every claim
marked ``depends_on_mode`` in the claims file: a different mode does not refute the paper's numbers. The claims
that hold for any mode (the trends of Figs 7-10) are still decided.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

from squeal_delay.errors import InputError
from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.pipeline.paper import printed_match

__all__ = [
    "TOLERANCES",
    "printed_tolerance",
    "scorecard_html",
    "scorecard_css",
    "status_slug",
    "STATUSES",
    "NOT_APPLICABLE",
    "SCORECARD_COLUMNS",
    "RESULT_KEYS",
    "read_claims",
    "evaluate_claims",
]

REPRODUCED = "reproduced"
WITHIN = "reproduced within printed precision"
DIFFERS = "differs"
NOT_APPLICABLE = "not applicable (the configured mode is not the paper's)"
STATUSES = (REPRODUCED, WITHIN, DIFFERS, NOT_APPLICABLE)

SCORECARD_COLUMNS = (
    "claim_id",
    "location",
    "claim",
    "paper_value",
    "computed_value",
    "tolerance",
    "status",
    "reason",
    "link",
)

#: The result files the evaluators read, by key.
RESULT_KEYS = (
    "pairs",
    "table1_vs_paper",
    "table1",
    "simulation_summary",
    "sim_vs_roots",
    "sweep_natural_frequency",
    "sweep_damping_ratio",
    "sweep_coupling",
    "onset",
    "disappearance",
    "tf_simulation",
    "amplitude",
)


def read_claims(path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def _csv(path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def _json(path) -> dict:
    return json.loads(Path(path).read_text(encoding="utf-8"))


def _match_status(match: str) -> str:
    return {"rounded": REPRODUCED, "truncated": WITHIN}.get(match, DIFFERS)


class _Results:
    def __init__(self, paths: dict):
        missing = [k for k in RESULT_KEYS if k not in paths]
        if missing:
            raise ValueError(f"missing result files for: {', '.join(missing)}")
        self.paths = paths
        self._cache: dict = {}

    def get(self, key):
        if key not in self._cache:
            path = str(self.paths[key])
            self._cache[key] = _json(path) if path.endswith(".json") else _csv(path)
        return self._cache[key]


def _pair(results, index: str, field: str):
    row = next(r for r in results.get("pairs") if r["pair"] == index)
    key = "omega_rad_s" if field == "omega" else "rekasius_T"
    value = float(row[key])
    match = row["omega_match" if field == "omega" else "rekasius_T_match"]
    reason = "" if match == "rounded" else f"printed digits match only when cut ({match})"
    return f"{value:.10g}", _match_status(match), reason


def _table1_row(results, index: str):
    row = next(r for r in results.get("table1_vs_paper") if r["paper_row"] == index)
    computed = (
        f"{float(row['tau_s']):.6g}; {int(row['root_tendency']):+d}; {row['unstable_before']}; "
        f"{float(row['freq_hz']):.2f}; {float(row['rekasius_T']):.4g}"
    )
    status = {"agrees": REPRODUCED, "agrees_if_truncated": WITHIN}.get(row["status"], DIFFERS)
    return computed, status, row["note"]


def _table1_complete(results):
    rows = results.get("table1_vs_paper")
    last = max(float(r["tau_s"]) for r in rows if r["paper_row"] == "8")
    omitted = [r for r in rows if r["status"] == "omitted_by_paper" and float(r["tau_s"]) <= last]
    computed = f"{sum(1 for r in rows if r['tau_s'] and float(r['tau_s']) <= last)} crossings"
    if not omitted:
        return computed, REPRODUCED, ""
    at = ", ".join(f"{float(r['tau_s']):.6g} s" for r in omitted)
    return computed, DIFFERS, f"the table leaves out the destabilizing crossings at {at}, so its later counts are low"


def _stable_intervals(results):
    intervals = results.get("table1")["stable_intervals_s"]
    computed = "; ".join(f"[{a:.6g}, {b:.6g})" for a, b in intervals[:2])
    printed = [("0", "0.000291"), ("0.00081", "0.00086")]
    matches = [printed_match(v, p) for (a, b), pair in zip(intervals, printed) for v, p in zip((a, b), pair)]
    if len(intervals) < 2:
        return computed, DIFFERS, "fewer than two stable intervals computed"
    if all(m == "rounded" for m in matches):
        return computed, REPRODUCED, ""
    if all(m != "no" for m in matches):
        return computed, WITHIN, "the printed ends 0.00081 and 0.00086 s are 0.000816 and 0.000868 s cut, not rounded"
    return computed, DIFFERS, "the stable intervals do not match the printed ends"


def _count_at(results, tau: float) -> int:
    t = results.get("table1")
    count = t["unstable_after_zero_delay"]
    for c in t["crossings"]:
        if c["tau_s"] < tau:
            count = c["unstable_after"]
    return count


def _unstable_count(results, tau: str):
    count = _count_at(results, float(tau))
    return str(count), (REPRODUCED if count == 2 else DIFFERS), "" if count == 2 else f"{count} unstable roots"


def _alternation(results):
    intervals = results.get("table1")["stable_intervals_s"]
    t = results.get("table1")
    alternates = len(intervals) >= 2
    last_end = intervals[-1][1] if intervals else 0.0
    computed = f"{len(intervals)} stable intervals up to {t['tau_max_s']:g} s, the last ending at {last_end:.6g} s"
    return (
        computed,
        (REPRODUCED if alternates else DIFFERS),
        (
            f"beyond {last_end:.6g} s the model stays unstable up to {t['tau_max_s']:g} s"
            if alternates
            else "stable and unstable regions do not alternate"
        ),
    )


def _crossing_freq(results, paper_value: str):
    f = max(p["freq_hz"] for p in results.get("table1")["frequencies"])
    match = printed_match(f, paper_value)
    return f"{f:.6f}", _match_status(match), "" if match == "rounded" else f"printed digits: {match}"


def _psd_freq(results, tau: str, paper_value: str):
    row = min(results.get("sim_vs_roots"), key=lambda r: abs(float(r["delay_s"]) - float(tau)))
    psd, root = float(row["psd_freq_hz"]), float(row["root_freq_hz"])
    linear = float(row["psd_freq_linear_history_hz"])
    match = printed_match(psd, paper_value)
    if match != "no":
        return f"{psd:.3f}", _match_status(match), ""
    return (
        f"{psd:.3f}",
        DIFFERS,
        (
            f"the rightmost root at {float(row['delay_s']):g} s is at {root:.3f} Hz and the simulated PSD peak at "
            f"{psd:.3f} Hz ({linear:.3f} Hz with Simulink-style linear history), "
            f"{psd - float(paper_value):.2f} Hz above the printed value"
        ),
    )


def _run_verdict(results, tau: str, expected: str):
    run = min(results.get("simulation_summary")["linear_runs"], key=lambda r: abs(r["delay_s"] - float(tau)))
    got = "unstable" if run["verdict"].startswith("unstable") else "stable"
    computed = f"{got} (envelope ratio {run['envelope_ratio_last_two_windows']:.3f})"
    return computed, (REPRODUCED if got == expected else DIFFERS), "" if got == expected else f"the run is {got}"


def _trend(results, parameter: str):
    s = results.get(f"sweep_{parameter}")
    t = s["trend"]
    against = [b for b in t["breaks"] if not b["follows_trend"]]
    computed = f"{t['expected']} at every step with a crossing" if t["holds_within_segments"] else "trend fails"
    if not t["holds_within_segments"]:
        return computed, DIFFERS, f"tau* goes against the trend inside the crossing regime ({t['violations'][0]})"
    reason = ""
    if against:
        b = against[0]
        reason = (
            f"except between {b['between'][0]:.6g} and {b['between'][1]:.6g}, where {b['reason']}, so tau* jumps "
            f"from {float(b['from']):.3g} to {float(b['to']):.3g} s"
        )
    return computed, REPRODUCED, reason


def _onset_offset(results):
    o = results.get("sweep_natural_frequency")["onset_minus_natural_hz"]
    if o["first"] is None:
        return "no onset frequency in the sweep", DIFFERS, "no swept natural frequency has a destabilizing crossing"
    computed = f"onset minus natural frequency from {o['first']:.1f} to {o['last']:.1f} Hz"
    return computed, (REPRODUCED if o["size_shrinks"] else DIFFERS), "" if o["size_shrinks"] else "does not shrink"


def _fig14_linear(results):
    fit = results.get("onset")["linear_fit_freq_hz_vs_delay_s"]
    computed = f"R^2 = {fit['r_squared']:.4f}, largest departure {fit['max_abs_deviation']:.1f} Hz"
    ok = fit["r_squared"] >= 0.99
    return computed, (REPRODUCED if ok else DIFFERS), "" if ok else "far from linear"


def _bounding(results):
    c = results.get("simulation_summary")["contact_run"]
    ok = c["bounded"] and c["contact_opens"]
    computed = f"bounded: {c['bounded']}, contact opens: {c['contact_opens']} (tau = {c['delay_s']:g} s)"
    return computed, (REPRODUCED if ok else DIFFERS), "" if ok else "not bounded by separation"


def _amplitude_preload(results):
    p = results.get("simulation_summary")["amplitude_vs_preload"]
    ok = p["slope_m_per_N"] > 0 and p["all_bounded"]
    computed = (
        f"proportional: {p['slope_m_per_N'] * 1e6:.4g} µm per N (largest departure {p['max_relative_departure']:.1e})"
    )
    return computed, (REPRODUCED if ok else DIFFERS), "" if ok else "amplitude does not rise with the preload"


def _threshold(results, paper_value: str):
    tau = results.get("disappearance")["threshold_delay_s"]
    match = printed_match(tau, paper_value)
    return f"{tau:.8g}", _match_status(match), "" if match == "rounded" else f"printed digits: {match}"


def _asymmetry(results):
    c = results.get("simulation_summary")["contact_run"]
    ratio = c["peak_ratio_positive_over_negative"]
    ok = abs(ratio - 1.0) > 0.02
    return f"positive/negative peak ratio {ratio:.3f}", (REPRODUCED if ok else DIFFERS), "" if ok else "symmetric"


def _freq_drop(results):
    m = results.get("tf_simulation")
    if m.get("drop_rel") is None:
        return "none", DIFFERS, m["reasons"].get("drop_rel", "")
    ok = m["drop_rel"] > 0.002
    computed = f"{100 * m['drop_rel']:.2f}% ({m['f_grow_hz']:.1f} to {m['f_bounded_hz']:.1f} Hz)"
    return computed, (REPRODUCED if ok else DIFFERS), "" if ok else "no clear drop"


def _freq_return(results):
    m = results.get("tf_simulation")
    if m.get("f_fade_hz") is None or m.get("f_grow_hz") is None:
        return "none", DIFFERS, m["reasons"].get("f_fade_hz", "no fade measured")
    computed = f"{m['f_fade_hz']:.1f} Hz while fading against {m['f_grow_hz']:.1f} Hz initially"
    rel = (m["f_fade_hz"] - m["f_grow_hz"]) / m["f_grow_hz"]
    if abs(rel) <= 2e-3:
        return computed, REPRODUCED, ""
    if m["f_fade_hz"] > m["f_bounded_hz"]:
        return (
            computed,
            DIFFERS,
            (
                f"the frequency rises again but ends {100 * rel:+.2f}% from its initial value: while fading it follows "
                "the rightmost root at the current, changed delay"
            ),
        )
    return computed, DIFFERS, "the frequency does not rise while fading"


def printed_tolerance(printed: str) -> str:
    """The decision rule of a printed number: the computed value must round to the printed digits, that is lie
    within half a unit of the last printed digit (``1733.4`` allows ±0.05); cut instead of rounded counts as
    reproduced within printed precision."""
    from decimal import Decimal

    exponent = Decimal(printed.strip()).as_tuple().exponent
    return f"±{float(Decimal(5).scaleb(exponent - 1)):g}: rounds to the printed digits"


#: The rule each evaluator decides its claim by, from the paper's value: the scorecard's tolerance column.
TOLERANCES = {
    "pair_omega": printed_tolerance,
    "pair_T": printed_tolerance,
    "table1_row": lambda v: "numbers round to their printed digits; tendency and counts exactly",
    "table1_complete": lambda v: "exactly: every crossing up to the last printed row listed",
    "stable_intervals": lambda v: "each end rounds to its printed digits",
    "unstable_count": lambda v: "exactly 2 roots with Re s > 0",
    "alternation": lambda v: "at least two stable delay intervals",
    "crossing_freq": printed_tolerance,
    "psd_freq": printed_tolerance,
    "run_verdict": lambda v: "last window's envelope above (grows) or below (decays) the one before",
    "trend": lambda v: "τ* moves the stated way at every sweep step inside a crossing regime",
    "onset_offset": lambda v: "|onset minus natural frequency| falls at every step of the sweep",
    "fig14_linear": lambda v: "straight-line fit with R² ≥ 0.99",
    "bounding": lambda v: "the run stays bounded and the contact opens",
    "amplitude_preload": lambda v: "amplitude rises with the preload (fitted slope > 0) and every run bounded",
    "threshold": printed_tolerance,
    "asymmetry": lambda v: "positive/negative peak ratio differs from 1 by more than 0.02",
    "freq_drop": lambda v: "drop from growth to bounded above 0.2%",
    "freq_return": lambda v: "fading frequency within 0.2% of the initial one",
}


def evaluate_claims(claims: list[dict], paths: dict, mode: ModeParameters = PAPER_MODE) -> list[dict]:
    """One scorecard row per claim (columns :data:`SCORECARD_COLUMNS`), for results computed with ``mode``."""
    results = _Results(paths)
    rows = []
    for c in claims:
        if c["depends_on_mode"] not in ("yes", "no"):
            raise InputError(
                f"claim {c['claim_id']}: depends_on_mode must be yes or no, got {c['depends_on_mode']!r}",
                parameter="depends_on_mode",
            )
        if mode != PAPER_MODE and c["depends_on_mode"] == "yes":
            reason = (
                f"the claim is about the paper's mode (f_n = {PAPER_MODE.natural_frequency_hz:g} Hz, zeta = "
                f"{PAPER_MODE.damping_ratio:g}, k_n = {PAPER_MODE.coupling_per_s2:g} 1/s^2); the results are for "
                f"f_n = {mode.natural_frequency_hz:g} Hz, zeta = {mode.damping_ratio:g}, "
                f"k_n = {mode.coupling_per_s2:g} 1/s^2"
            )
            rows.append(
                {k: c[k] for k in ("claim_id", "location", "claim", "paper_value", "link")}
                | {"computed_value": "", "tolerance": "", "status": NOT_APPLICABLE, "reason": reason}
            )
            continue
        name, *args = c["evaluator"].split(":")
        if name in ("crossing_freq", "threshold"):
            args.append(c["paper_value"])
        if name == "psd_freq":
            args.append(c["paper_value"])
        fn = {
            "pair_omega": lambda r, i: _pair(r, i, "omega"),
            "pair_T": lambda r, i: _pair(r, i, "T"),
            "table1_row": _table1_row,
            "table1_complete": _table1_complete,
            "stable_intervals": _stable_intervals,
            "unstable_count": _unstable_count,
            "alternation": _alternation,
            "crossing_freq": _crossing_freq,
            "psd_freq": _psd_freq,
            "run_verdict": _run_verdict,
            "trend": _trend,
            "onset_offset": _onset_offset,
            "fig14_linear": _fig14_linear,
            "bounding": _bounding,
            "amplitude_preload": _amplitude_preload,
            "threshold": _threshold,
            "asymmetry": _asymmetry,
            "freq_drop": _freq_drop,
            "freq_return": _freq_return,
        }.get(name)
        if fn is None:
            raise InputError(f"claim {c['claim_id']}: unknown evaluator {c['evaluator']!r}", parameter="evaluator")
        computed, status, reason = fn(results, *args)
        rows.append(
            {k: c[k] for k in ("claim_id", "location", "claim", "paper_value", "link")}
            | {"computed_value": computed, "tolerance": TOLERANCES[name](c["paper_value"]), "status": status}
            | {"reason": reason}
        )
    return rows


def status_slug(status: str) -> str:
    """The CSS class of a status: ``differs``, ``reproduced-within-printed-precision``, ``not-applicable``."""
    return "-".join(status.split(" (")[0].split())


def scorecard_css() -> str:
    """The style that lets a reader filter the scorecard by status with the radio buttons of
    :func:`scorecard_html` (CSS ``:has``; the report runs no script)."""
    rules = [
        f"body:has(#show-{status_slug(s)}:checked) table.scorecard tbody tr:not(.status-{status_slug(s)}) "
        "{ display: none; }"
        for s in STATUSES
    ]
    colours = {REPRODUCED: "#e6f4ea", WITHIN: "#fff7e0", DIFFERS: "#fde8e8", NOT_APPLICABLE: "#f0f0f0"}
    rules += [f"table.scorecard tr.status-{status_slug(s)} {{ background: {c}; }}" for s, c in colours.items()]
    rules.append(".scorecard-filter label { margin-right: 0.9rem; cursor: pointer; }")
    rules.append("table.scorecard td, table.scorecard th { text-align: left; }")
    return "\n".join(rules)


def scorecard_html(rows: list[dict], hide_not_applicable: bool = False) -> str:
    """The scorecard as HTML: a filter by status (counts in the labels), the claims that differ linked first
    with their reasons, then the table in the paper's order with the tolerance each claim was decided with.

    ``rows`` are the scorecard's rows (:data:`SCORECARD_COLUMNS`, as in ``results/tables/scorecard.csv``);
    every cell is escaped."""
    import html

    e = html.escape
    if hide_not_applicable:
        rows = [r for r in rows if r["status"] != NOT_APPLICABLE]
    counts = {s: sum(1 for r in rows if r["status"] == s) for s in STATUSES}
    order = (DIFFERS, WITHIN, REPRODUCED, NOT_APPLICABLE)
    options = [
        f'<input type="radio" name="scorecard-status" id="show-all" checked><label for="show-all">all '
        f"({len(rows)})</label>"
    ]
    options += [
        f'<input type="radio" name="scorecard-status" id="show-{status_slug(s)}">'
        f'<label for="show-{status_slug(s)}">{e(s)} ({counts[s]})</label>'
        for s in order
        if counts[s]
    ]
    parts = [f'<div class="scorecard-filter" role="group" aria-label="show claims by status">{"".join(options)}</div>']
    differ = [r for r in rows if r["status"] == DIFFERS]
    if differ:
        items = "".join(
            f'<li><a href="#claim-{e(r["claim_id"])}">{e(r["location"])}: {e(r["claim"])}</a> &mdash; '
            f"{e(r['reason'])}</li>"
            for r in differ
        )
        parts.append(f'<p><strong>{len(differ)} claims differ:</strong></p><ol class="differs">{items}</ol>')
    body = "".join(
        f'<tr class="status-{status_slug(r["status"])}" id="claim-{e(r["claim_id"])}">'
        f'<td><a href="#{e(r["link"])}">{e(r["location"])}</a></td><td>{e(r["claim"])}</td>'
        f"<td>{e(r['paper_value'])}</td><td>{e(r['computed_value'])}</td><td>{e(r['tolerance'])}</td>"
        f"<td>{e(r['status'])}</td><td>{e(r['reason'])}</td></tr>"
        for r in rows
    )
    head = "".join(f"<th>{h}</th>" for h in ("where", "claim", "paper", "computed", "tolerance", "status", "reason"))
    parts.append(f'<table class="scorecard"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>')
    return "\n".join(parts)
