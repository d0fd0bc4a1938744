"""A set of coupled models whose answers are known in closed form, asked through ``coupled-stability`` and
``coupled-roots`` as a user asks them.

Each model is k independent modes of Eq. (1) (M0 = I, C0 = diag(2 n_i), K0 = diag(omega_i^2), D0 = diag(k_i)),
hidden by random nonsingular transforms: M = P Q, C = P C0 Q, K = P K0 Q, D = P D0 Q. Then
det(s^2 M + s C + K - z D) = det P det Q prod_i (s^2 + 2 n_i s + omega_i^2 - z k_i), so the model's roots are the
union of the modes' roots, while every matrix is full and non-symmetric. The truth comes from the one-mode direct
method (:mod:`squeal_delay.stability.direct`, the paper's closed forms) and the one-mode collocation
(:mod:`squeal_delay.stability.spectrum`), which share no code with the coupled routes:

- the crossings are the union of the modes' crossings: equal modes cross together (a double or triple root);
- the counts are sums of the modes' counts, the delay margin the smallest of the modes' tau*;
- the rightmost roots are the union of the modes' rightmost roots.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from squeal_delay.cli.main import main
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.stability.direct import analyse, minimum_delay
from squeal_delay.stability.spectrum import rightmost_roots

PAPER = (1500.0, 0.005, 3.0e7)
#: (name, modes as (natural_frequency_hz, damping_ratio, coupling_per_s2), tau_max_s)
CASES = [
    ("paper_alone_hidden_in_one_dof", [PAPER], 0.0035),
    ("paper_and_a_stiff_mode", [PAPER, (4200.0, 0.01, 2.0e8)], 0.002),
    ("two_kHz_modes_windows_of_stability", [(1800.0, 0.004, 4.0e7), (3100.0, 0.012, 1.5e8)], 0.002),
    ("divergence_at_zero_delay", [(1500.0, 0.005, 1.0e8), (2400.0, 0.008, 6.0e7)], 0.0015),
    ("delay_independent_pair", [(1500.0, 0.005, 5.0e5), (2600.0, 0.02, 1.0e6)], 0.003),
    ("one_stable_one_independent", [(1500.0, 0.005, 5.0e5), (2400.0, 0.008, 6.0e7)], 0.002),
    ("negative_coupling_one_crossing", [(1500.0, 0.005, -1.0e8), (900.0, 0.02, 1.0e7)], 0.003),
    ("disc_doublet", [(1800.0, 0.002, 3.0e7), (1800.0, 0.002, 3.0e7)], 0.0015),
    ("doublet_and_a_pad_mode", [(1800.0, 0.002, 3.0e7), (1800.0, 0.002, 3.0e7), (2700.0, 0.01, 9.0e7)], 0.0012),
    ("triple_root", [(2400.0, 0.008, 6.0e7)] * 3, 0.0012),
    ("two_doublets", [(1800.0, 0.002, 3.0e7)] * 2 + [(4300.0, 0.003, 2.0e8)] * 2, 0.0008),
    (
        "five_brake_modes",
        [(1200.0, 0.01, 1e7), (2300.0, 0.006, 5e7), (3400.0, 0.01, 1.2e8), PAPER, (6800.0, 0.02, 4e8)],
        0.0008,
    ),
    (
        "six_modes_mixed",
        [
            (700.0, 0.03, 4e6),
            (1500.0, 0.005, 3e7),
            (1500.0, 0.005, 3e7),
            (2500.0, 0.001, 1e8),
            (5200.0, 0.015, -2e8),
            (8000.0, 0.02, 1e6),
        ],
        0.0006,
    ),
    ("low_frequency_moan_pair", [(150.0, 0.02, 4.0e5), (320.0, 0.03, 2.0e6)], 0.03),
    ("undamped_pair_moved_left", [(1500.0, 0.0, 3.0e7), (2400.0, 0.0, 6.0e7)], 0.002),
    ("undamped_mode_moved_right", [(1500.0, 0.0, -3.0e7), (2400.0, 0.01, 6.0e7)], 0.002),
    ("heavily_damped_pair", [(800.0, 0.05, 2.0e7), (1600.0, 0.08, 4.0e7)], 0.004),
    ("lightly_damped_high_pair", [(9500.0, 0.001, 1.0e9), (12000.0, 0.002, 2.0e9)], 0.0003),
]


def hidden_model(modes, seed: int) -> dict:
    """The model file (as a mapping) of ``modes`` hidden by random transforms P, Q (module doc)."""
    rng = np.random.default_rng(seed)
    k = len(modes)
    w = np.array([2 * math.pi * f for f, _, _ in modes])
    c0 = np.diag([2 * z * wi for (_, z, _), wi in zip(modes, w)])
    k0, d0 = np.diag(w**2), np.diag([kn for _, _, kn in modes])
    p = np.eye(k) + 0.4 * rng.standard_normal((k, k))
    q = np.eye(k) + 0.4 * rng.standard_normal((k, k))
    return {
        "mass_kg": (p @ q).tolist(),
        "damping_N_s_per_m": (p @ c0 @ q).tolist(),
        "stiffness_N_per_m": (p @ k0 @ q).tolist(),
        "delayed_stiffness_N_per_m": (p @ d0 @ q).tolist(),
    }


def expected_crossings(modes, tau_max_s):
    """The union of the modes' crossings, equal ones merged, with summed counts: (delay, omega, tendency,
    multiplicity, unstable_after). An undamped mode's delay-free roots +-i sqrt(omega^2 - k) lie on the axis: a row
    at tau = 0, whose tendency is where the direct method puts them for small tau > 0."""
    analyses = [analyse(ModeParameters(*m), tau_max_s) for m in modes]
    rows = sorted((c.delay_s, c.omega_rad_s, c.root_tendency) for a in analyses for c in a.crossings)
    axis = [
        (0.0, math.sqrt((2 * math.pi * f) ** 2 - kn), 1 if a.unstable_after_zero_delay else -1)
        for (f, z, kn), a in zip(modes, analyses)
        if z == 0.0
    ]
    rows = sorted(axis) + rows
    merged: list[list] = []
    for d, w, t in rows:
        if merged and abs(merged[-1][0] - d) <= 1e-9 * d and abs(merged[-1][1] - w) <= 1e-9 * w:
            merged[-1][3] += 1
            continue
        merged.append([d, w, t, 1])
    out = []
    for d, w, t, m in merged:
        after = sum(int(a.unstable_count(min(d * (1 + 1e-9), tau_max_s) if d > 0 else 1e-12)) for a in analyses)
        out.append((d, w, t, m, after))
    return out, sum(a.unstable_after_zero_delay for a in analyses)


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name, modes, tau_max_s", CASES, ids=[c[0] for c in CASES])
def test_coupled_stability_gives_the_closed_form_answers(name, modes, tau_max_s, tmp_path, capsys):
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(hidden_model(modes, seed=len(name))))
    got = run_json(capsys, ["coupled-stability", str(path), "--tau-max-s", str(tau_max_s), "--format", "json"])
    want, at_zero = expected_crossings(modes, tau_max_s)
    assert got["dof"] == len(modes)
    assert got["unstable_at_zero_delay"] == at_zero
    crossings = got["crossings"]
    assert [(c["root_tendency"], c["multiplicity"], c["unstable_after"]) for c in crossings] == [
        (t, m, after) for _, _, t, m, after in want
    ]
    for c, (d, w, *_) in zip(crossings, want):
        assert c["delay_s"] == pytest.approx(d, rel=1e-8)
        assert c["omega_rad_s"] == pytest.approx(w, rel=1e-8)
    tau, onset = minimum_delay(ModeArrays.from_parameters(*(np.array(col, dtype=float) for col in zip(*modes))))
    margin = float(np.min(tau))
    if margin == math.inf:
        assert got["delay_margin_s"] is None and got["delay_independent"] is True
    elif margin == 0.0:
        assert got["delay_margin_s"] == 0.0
    else:
        assert got["delay_margin_s"] == pytest.approx(margin, rel=1e-8)
        assert got["onset_freq_hz"] == pytest.approx(float(onset[np.argmin(tau)]), rel=1e-8)


@pytest.mark.parametrize(
    "name, delay_s",
    [
        ("paper_and_a_stiff_mode", 0.0005),
        ("disc_doublet", 0.0004),
        ("triple_root", 0.0003),
        ("divergence_at_zero_delay", 0.0002),
        ("two_kHz_modes_windows_of_stability", 0.0009),
    ],
)
def test_coupled_roots_gives_the_union_of_the_modes_roots(name, delay_s, tmp_path, capsys):
    modes = next(m for n, m, _ in CASES if n == name)
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(hidden_model(modes, seed=len(name))))
    count = 2 * len(modes)
    got = run_json(
        capsys, ["coupled-roots", str(path), "--delay-s", str(delay_s), "--count", str(count), "--format", "json"]
    )
    truth = sorted(
        (r.value for m in modes for r in rightmost_roots(ModeParameters(*m), delay_s, 6) if r.value.imag >= 0),
        key=lambda s: -s.real,
    )[: len(got)]
    assert len(got) >= len(modes)  # at least each mode's rightmost pair
    for row, s in zip(got, truth):
        found = complex(row["real"], row["imag"])
        assert abs(found - s) <= 1e-8 * abs(s)
        assert row["residual"] < 1e-10
