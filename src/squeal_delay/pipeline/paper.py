"""The paper's printed values (Table 1 and the (omega, T) pairs of Sec. 3.1) and the comparison with them.

A computed value *agrees to the printed digits* when rounding it to the printed number's last digit
gives the printed number (``rounded``). The paper sometimes cuts digits instead of rounding them;
a value that matches only when cut is reported as ``truncated``, and anything else as ``no``.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from decimal import ROUND_DOWN, ROUND_HALF_EVEN, Decimal, InvalidOperation
from pathlib import Path

from squeal_delay.errors import InputError
from squeal_delay.stability.direct import StabilityAnalysis

__all__ = [
    "PrintedTableRow",
    "TABLE1_COMPARISON_COLUMNS",
    "PAIR_COMPARISON_COLUMNS",
    "printed_match",
    "read_table1",
    "read_rekasius_pairs",
    "compare_table1",
    "compare_rekasius_pairs",
]

_TABLE1_FIELDS = ("row", "tau_s", "root_tendency", "unstable_count", "freq_hz", "rekasius_T")
_PAIR_FIELDS = ("pair", "omega_rad_s", "rekasius_T")

TABLE1_COMPARISON_COLUMNS = (
    "tau_s",
    "freq_hz",
    "rekasius_T",
    "root_tendency",
    "unstable_before",
    "unstable_after",
    "sequence_index",
    "paper_row",
    "paper_tau_s",
    "paper_freq_hz",
    "paper_rekasius_T",
    "paper_root_tendency",
    "paper_unstable_before",
    "paper_unstable_after",
    "tau_match",
    "freq_match",
    "rekasius_T_match",
    "root_tendency_match",
    "unstable_before_match",
    "unstable_after_match",
    "status",
    "note",
)

PAIR_COMPARISON_COLUMNS = (
    "pair",
    "omega_rad_s",
    "paper_omega_rad_s",
    "omega_match",
    "rekasius_T",
    "paper_rekasius_T",
    "rekasius_T_match",
    "freq_hz",
)


@dataclass(frozen=True)
class PrintedTableRow:
    """One row of Table 1 as printed: every field is the paper's string ('' where it prints a dots row)."""

    row: int
    tau_s: str
    root_tendency: str
    unstable_count: str
    freq_hz: str
    rekasius_T: str


def printed_match(value: float, printed: str) -> str:
    """'rounded', 'truncated' or 'no': does ``value`` reproduce ``printed`` to its last printed digit?"""
    try:
        target = Decimal(printed.strip())
    except InvalidOperation:
        raise InputError(f"not a printed number: {printed!r}") from None
    exact = Decimal(repr(float(value)))
    quantum = Decimal(1).scaleb(target.as_tuple().exponent)
    if exact.quantize(quantum, rounding=ROUND_HALF_EVEN) == target:
        return "rounded"
    if exact.quantize(quantum, rounding=ROUND_DOWN) == target:
        return "truncated"
    return "no"


def _read_csv(path, fields: tuple[str, ...]) -> list[dict]:
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8") as handle:
            reader = csv.DictReader(handle)
            if tuple(reader.fieldnames or ()) != fields:
                raise InputError(
                    f"{path}: expected the columns {','.join(fields)}, found {reader.fieldnames}", parameter="path"
                )
            return list(reader)
    except FileNotFoundError:
        raise InputError(f"{path}: file not found", parameter="path") from None


def read_table1(path) -> list[PrintedTableRow]:
    """Read the transcription of Table 1 (``data/paper/table1.csv``; columns in its README)."""
    return [
        PrintedTableRow(int(r["row"]), *(r[f].strip() for f in _TABLE1_FIELDS[1:]))
        for r in _read_csv(path, _TABLE1_FIELDS)
    ]


def read_rekasius_pairs(path) -> list[dict]:
    """Read the printed (omega, T) pairs of Sec. 3.1 (``data/paper/rekasius_pairs.csv``)."""
    return [{k: r[k].strip() for k in _PAIR_FIELDS} for r in _read_csv(path, _PAIR_FIELDS)]


def _status(matches: list[str]) -> str:
    if any(m == "no" for m in matches):
        return "differs"
    if any(m == "truncated" for m in matches):
        return "agrees_if_truncated"
    return "agrees"


def compare_table1(analysis: StabilityAnalysis, printed: list[PrintedTableRow]) -> list[dict]:
    """One row per computed crossing (ascending tau), set beside the printed row it matches, if any.

    A printed row matches the computed crossing whose delay reproduces its printed tau (rounded or
    cut), preferring one whose frequency also matches. The printed count of a row is the count before
    its delay; the count after is the next printed row's. Printed rows that match no computed crossing
    are appended with status ``not_computed``.
    """
    crossings = list(analysis.crossings)
    with_tau = [r for r in printed if r.tau_s]
    matched: dict[int, PrintedTableRow] = {}
    for prow in with_tau:
        candidates = [
            i for i, c in enumerate(crossings) if i not in matched and printed_match(c.delay_s, prow.tau_s) != "no"
        ]
        if prow.freq_hz:
            candidates.sort(key=lambda i: printed_match(crossings[i].freq_hz, prow.freq_hz) == "no")
        if candidates:
            matched[candidates[0]] = prow
    next_count = {r.row: printed[k + 1].unstable_count if k + 1 < len(printed) else "" for k, r in enumerate(printed)}
    omitted = [c for i, c in enumerate(crossings) if i not in matched]

    out = []
    for i, c in enumerate(crossings):
        row = {
            "tau_s": c.delay_s,
            "freq_hz": c.freq_hz,
            "rekasius_T": c.rekasius_T_s,
            "root_tendency": c.root_tendency,
            "unstable_before": c.unstable_before,
            "unstable_after": c.unstable_after,
            "sequence_index": c.sequence_index,
        }
        prow = matched.get(i)
        if prow is None:
            row.update(
                status="omitted_by_paper",
                note=(
                    f"not in the paper's table: an RT = {c.root_tendency:+d} crossing of the {c.freq_hz:.2f} Hz "
                    f"sequence (l = {c.sequence_index})"
                ),
            )
            out.append(row)
            continue
        after = next_count[prow.row]
        matches = {
            "tau_match": printed_match(c.delay_s, prow.tau_s),
            "freq_match": printed_match(c.freq_hz, prow.freq_hz) if prow.freq_hz else "",
            "rekasius_T_match": printed_match(c.rekasius_T_s, prow.rekasius_T) if prow.rekasius_T else "",
            "root_tendency_match": "yes" if int(prow.root_tendency) == c.root_tendency else "no",
            "unstable_before_match": "yes" if int(prow.unstable_count) == c.unstable_before else "no",
            "unstable_after_match": ("yes" if int(after) == c.unstable_after else "no") if after else "",
        }
        status = _status([m for m in matches.values() if m])
        notes = []
        cut = [k.removesuffix("_match") for k, m in matches.items() if m == "truncated"]
        if cut:
            verb = "is" if len(cut) == 1 else "are"
            notes.append(
                f"printed {' and '.join(cut)} {verb} the computed value cut to the printed digits, not rounded"
            )
        wrong = [k.removesuffix("_match") for k, m in matches.items() if m == "no"]
        if wrong:
            earlier = [o for o in omitted if o.delay_s <= c.delay_s]
            text = "differs in " + ", ".join(wrong)
            if earlier and any(w.startswith("unstable") for w in wrong):
                text += "; the paper's counts leave out the crossing(s) at " + ", ".join(
                    f"{o.delay_s:.6g} s" for o in earlier
                )
            notes.append(text)
        row.update(
            paper_row=prow.row,
            paper_tau_s=prow.tau_s,
            paper_freq_hz=prow.freq_hz,
            paper_rekasius_T=prow.rekasius_T,
            paper_root_tendency=prow.root_tendency,
            paper_unstable_before=prow.unstable_count,
            paper_unstable_after=after,
            status=status,
            note="; ".join(notes),
            **matches,
        )
        out.append(row)
    for prow in with_tau:
        if prow not in matched.values():
            out.append(
                {
                    "paper_row": prow.row,
                    "paper_tau_s": prow.tau_s,
                    "paper_freq_hz": prow.freq_hz,
                    "paper_rekasius_T": prow.rekasius_T,
                    "paper_root_tendency": prow.root_tendency,
                    "paper_unstable_before": prow.unstable_count,
                    "status": "not_computed",
                    "note": "no computed crossing reproduces this printed delay",
                }
            )
    return out


def compare_rekasius_pairs(analysis: StabilityAnalysis, printed: list[dict]) -> list[dict]:
    """The printed (omega, T) pairs of Sec. 3.1 beside the computed pair nearest in omega."""
    out = []
    for p in printed:
        target = float(p["omega_rad_s"])
        if not analysis.frequencies:
            out.append(
                {
                    "pair": int(p["pair"]),
                    "paper_omega_rad_s": p["omega_rad_s"],
                    "paper_rekasius_T": p["rekasius_T"],
                    "omega_match": "no",
                    "rekasius_T_match": "no",
                }
            )
            continue
        f = min(analysis.frequencies, key=lambda f: abs(f.omega_rad_s - target))
        out.append(
            {
                "pair": int(p["pair"]),
                "omega_rad_s": f.omega_rad_s,
                "paper_omega_rad_s": p["omega_rad_s"],
                "omega_match": printed_match(f.omega_rad_s, p["omega_rad_s"]),
                "rekasius_T": f.rekasius_T_s,
                "paper_rekasius_T": p["rekasius_T"],
                "rekasius_T_match": printed_match(f.rekasius_T_s, p["rekasius_T"]),
                "freq_hz": f.freq_hz,
            }
        )
    return out
