"""The mode sheet: reading and checking it, and each mode's regime, tau* and onset frequency.

The closed form of the library (Rekasius substitution, squeal_delay.stability.direct) is checked against an
independent route written here: the crossing frequencies from numpy's roots of the quartic
|omega_n^2 - omega^2 + 2 i n omega|^2 = k_n^2, and the delays from the phase of exp(-i omega tau) =
(omega_n^2 - omega^2 + 2 i n omega) / k_n, keeping the smallest delay whose crossing is destabilizing
(sign of Re ds/dtau, Eq. (4)).
"""

import cmath
import math
import subprocess
import sys

import numpy as np
import pytest

from squeal_delay.errors import ModeSheetError
from squeal_delay.stability.modesheet import (
    PROPENSITY_COLUMNS,
    propensity_ranking,
    propensity_table,
    read_mode_sheet,
)

HEADER = "mode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\tlabel\n"


def independent(f_hz: float, zeta: float, kn: float):
    """(regime, tau*, onset Hz) by the quartic in omega and the phase of exp(-i omega tau)."""
    wn = 2 * math.pi * f_hz
    n = zeta * wn
    wn2 = wn * wn
    if kn == 0.0:  # no feedback: the delay plays no part
        return "delay_independent", math.inf, None
    if abs(kn - wn2) <= 1e-12 * wn2:
        regime = "zero_root"
    elif kn > wn2:
        return "unstable_at_zero", 0.0, None
    # omega^4 + (4 n^2 - 2 wn^2) omega^2 + wn^4 - kn^2 = 0 in y = omega^2
    y = np.roots([1.0, 4 * n * n - 2 * wn2, wn2 * wn2 - kn * kn])
    omegas = sorted(math.sqrt(r.real) for r in y if abs(r.imag) <= 1e-9 * abs(r) and r.real > 1e-9 * wn2)
    if abs(kn - wn2) > 1e-12 * wn2:
        regime = {2: "two_crossings", 1: "one_crossing", 0: "delay_independent"}[len(omegas)]
    best = (math.inf, None)
    for w in omegas:
        e = (wn2 - w * w + 2j * n * w) / kn  # = exp(-i w tau)
        base = (-cmath.phase(e)) % (2 * math.pi) / w
        s = 1j * w
        ds = -s * kn * e / (2 * s + 2 * n + kn * base * e)
        if ds.real > 0 and base < best[0]:
            best = (base, w / (2 * math.pi))
    return regime, best[0], best[1]


def sheet_text(rows):
    return HEADER + "".join("\t".join(str(v) for v in row) + "\n" for row in rows)


def many_modes(rng, count):
    """Modes across every regime, in random order."""
    rows = []
    for i in range(count):
        f = float(rng.uniform(300, 9000))
        z = float(rng.choice([0.0, 10 ** rng.uniform(-4, -0.5)]))
        wn2 = (2 * math.pi * f) ** 2
        kind = i % 6
        if kind == 0:  # inside the delay-independent band (which needs damping)
            z = max(z, 1e-3)
            kn = float(rng.uniform(-1, 1) * 2 * z * math.sqrt(max(1 - z * z, 0)) * wn2 * 0.9)
        elif kind == 1:  # two crossings
            kn = float(rng.uniform(0.05, 0.95) * wn2 * rng.choice([-1, 1]))
        elif kind == 2:  # one crossing
            kn = float(-rng.uniform(1.05, 5) * wn2)
        elif kind == 3:  # unstable at zero delay
            kn = float(rng.uniform(1.05, 5) * wn2)
        elif kind == 4:  # zero root
            kn = wn2
        else:
            kn = float(10 ** rng.uniform(5, 9))
        rows.append((f"m{i:03d}", repr(f), repr(z), repr(kn), f"mode {i}"))
    return rows


def test_dozens_of_modes_agree_with_an_independent_closed_form(tmp_path):
    rng = np.random.default_rng(20261213)
    rows = many_modes(rng, 60)
    path = tmp_path / "brake.tsv"
    path.write_text(sheet_text(rows))
    table = propensity_table(read_mode_sheet(path))
    assert list(table) == list(PROPENSITY_COLUMNS)
    assert list(table["mode"]) == [r[0] for r in rows]  # the sheet's order
    seen = set()
    for i, (_, f, z, kn, _) in enumerate(rows):
        regime, tau, onset = independent(float(f), float(z), float(kn))
        seen.add(regime)
        assert table["regime"][i] == regime, rows[i]
        if math.isinf(tau) or tau == 0.0:  # unstable at tau = 0 (or 0+ for n = 0), or no delay destabilizes it
            assert table["min_delay_s"][i] == tau, rows[i]
        else:
            assert table["min_delay_s"][i] == pytest.approx(tau, rel=1e-9), rows[i]
        if onset is None:
            assert math.isnan(table["onset_freq_hz"][i]), rows[i]
        else:
            assert table["onset_freq_hz"][i] == pytest.approx(onset, rel=1e-9), rows[i]
        assert bool(table["unstable_at_zero_delay"][i]) == (regime == "unstable_at_zero")
    assert seen == {"two_crossings", "one_crossing", "delay_independent", "unstable_at_zero", "zero_root"}


def test_the_paper_mode_in_a_sheet_gives_table1_first_crossing(tmp_path):
    path = tmp_path / "s.tsv"
    path.write_text(sheet_text([("paper", "1500.0", "0.005", "3.0e+7", "")]))
    table = propensity_table(read_mode_sheet(path))
    assert f"{table['min_delay_s'][0]:.6f}" == "0.000291"  # Table 1, row 1 (printed 0.000291 s)
    assert round(table["onset_freq_hz"][0], 2) == 1734.78  # Table 1, 1734.78 Hz


def test_ranking_puts_the_first_mode_to_squeal_first():
    table = {"min_delay_s": np.array([3e-4, np.inf, 0.0, 1e-4, 3e-4])}
    assert list(propensity_ranking(table)) == [2, 3, 0, 4, 1]


def test_the_bundled_sheet_shows_every_regime_it_promises():
    table = propensity_table(read_mode_sheet("config/modes.tsv"))
    regimes = dict(zip(table["mode"], table["regime"]))
    assert regimes["paper"] == "two_crossings"
    assert {"one_crossing", "delay_independent", "unstable_at_zero"} <= set(regimes.values())


BAD_SHEETS = [
    (HEADER + "a\t1500\t0.005\t3e7\t\na\t1600\t0.005\t3e7\t\n", ["row 2", "'mode'", "also the name of row 1"]),
    ("mode\tnatural_frequency_hz\tcoupling_per_s2\na\t1500\t3e7\n", ["missing column", "'damping_ratio'"]),
    (HEADER + "a\tfast\t0.005\t3e7\t\n", ["row 1", "'natural_frequency_hz'", "text where a number belongs"]),
    (HEADER + "a\t1500\t-0.01\t3e7\t\n", ["row 1", "'damping_ratio'", "0 <= value"]),
    (HEADER + "a\t0\t0.005\t3e7\t\n", ["row 1", "'natural_frequency_hz'", "1e-3 <= value"]),
    ("", ["empty"]),
    (HEADER, ["no mode"]),
    (HEADER.replace("\t", ","), ["separated by commas", "tab-separated"]),
    (HEADER + "a\t1500\t0.005\n", ["row 1", "3 cells", "5 columns"]),
    (HEADER + "a b\t1500\t0.005\t3e7\t\n", ["row 1", "'mode'", "letters, digits"]),
    (HEADER + "a\tnan\t0.005\t3e7\t\n", ["row 1", "'natural_frequency_hz'"]),
    (HEADER.replace("label", "colour") + "a\t1500\t0.005\t3e7\tred\n", ["unknown column", "'colour'"]),
]


@pytest.mark.parametrize("text, fragments", BAD_SHEETS)
def test_a_bad_sheet_is_named_by_row_and_column(tmp_path, text, fragments):
    path = tmp_path / "brake.tsv"
    path.write_text(text)
    with pytest.raises(ModeSheetError) as err:
        read_mode_sheet(path)
    message = str(err.value)
    assert "brake.tsv" in message
    for fragment in fragments:
        assert fragment in message, message


def test_comments_and_a_missing_label_are_fine(tmp_path):
    path = tmp_path / "s.tsv"
    path.write_text(
        "# from the CEA of 2026-11\nmode\tnatural_frequency_hz\tdamping_ratio\tcoupling_per_s2\n"
        "a\t1500\t0.005\t3e7\n# a comment\nb\t1600\t0.01\t2e7\n"
    )
    sheet = read_mode_sheet(path)
    assert sheet.names == ("a", "b") and sheet.labels == ("", "")


@pytest.mark.slow
def test_ten_thousand_modes_through_the_command_line(tmp_path):
    rng = np.random.default_rng(7)
    rows = many_modes(rng, 10_000)
    path = tmp_path / "big.tsv"
    path.write_text(sheet_text(rows))
    proc = subprocess.run(
        [sys.executable, "-m", "squeal_delay.cli.main", "propensity", str(path), "--format", "csv"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == ",".join(PROPENSITY_COLUMNS) and len(lines) == 10_001
    spot = [int(i) for i in rng.integers(0, 10_000, 25)]
    for i in spot:
        cells = lines[i + 1].split(",")
        regime, tau, _ = independent(*(float(v) for v in rows[i][1:4]))
        assert cells[0] == rows[i][0] and cells[5] == regime
        if 0 < tau < math.inf:
            assert float(cells[6]) == pytest.approx(tau, rel=1e-9)


EDGE_MODES = [
    ("no_coupling", 1500.0, 0.005, 0.0),
    ("no_coupling_no_damping", 1500.0, 0.0, 0.0),  # the double-root boundary itself
    ("overdamped", 1500.0, 2.0, 3e7),
    ("overdamped_negative", 1500.0, 2.0, -1e8),
    ("undamped_positive", 1500.0, 0.0, 3e7),
    ("undamped_negative", 1500.0, 0.0, -3e7),  # roots on the axis at tau = 0 move right: tau* = 0+
    ("negative_boundary", 1500.0, 0.005, -((2 * math.pi * 1500.0) ** 2)),
    ("zero_root", 1500.0, 0.005, (2 * math.pi * 1500.0) ** 2),
    ("largest_values", 1e6, 10.0, 1e14),
    ("high_frequency", 1e6, 0.005, 1e12),
    ("critical_zeta", 1500.0, 1 / math.sqrt(2), 5e7),
]


def test_edge_modes_agree_with_the_independent_closed_form(tmp_path):
    path = tmp_path / "edges.tsv"
    path.write_text(sheet_text([(name, repr(f), repr(z), repr(k), "") for name, f, z, k in EDGE_MODES]))
    table = propensity_table(read_mode_sheet(path))
    for i, (name, f, z, k) in enumerate(EDGE_MODES):
        regime, tau, onset = independent(f, z, k)
        assert table["regime"][i] == regime, name
        assert table["min_delay_s"][i] == pytest.approx(tau, rel=1e-9), name
        if onset is None:
            assert math.isnan(table["onset_freq_hz"][i]), name
        else:
            assert table["onset_freq_hz"][i] == pytest.approx(onset, rel=1e-9), name
