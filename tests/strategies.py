"""Parameter sets across every regime of Eq. (1), for property tests (hypothesis strategies)."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from squeal_delay.model.mode import ModeParameters

REGIME_LABELS = ("two_frequencies", "one_frequency", "no_crossing", "undamped", "negative_coupling", "overdamped")


@st.composite
def modes(draw, regime: str | None = None) -> ModeParameters:
    """A mode in the named regime (or any): the coupling is drawn relative to the analytic boundaries
    |k_n| = 2 n sqrt(omega_n^2 - n^2) (no crossing below) and |k_n| = omega_n^2 (one frequency above)."""
    regime = regime or draw(st.sampled_from(REGIME_LABELS))
    f = draw(st.floats(200.0, 4000.0))
    zeta = draw(st.floats(0.001, 0.3))
    sign = draw(st.sampled_from((1.0, -1.0)))
    if regime == "undamped":
        zeta = 0.0
    if regime == "overdamped":
        zeta = draw(st.floats(0.75, 2.0))
    wn2 = (2 * math.pi * f) ** 2
    lower = 2 * zeta * math.sqrt(max(1 - zeta * zeta, 0.0))  # |k_n| / omega_n^2 of the double-root boundary
    if regime in ("two_frequencies", "negative_coupling"):
        ratio = draw(st.floats(lower + 0.02 * (1 - lower), 0.97))
        sign = -1.0 if regime == "negative_coupling" else sign
    elif regime == "one_frequency":
        ratio = draw(st.floats(1.03, 4.0))
    elif regime == "no_crossing":
        ratio = draw(st.floats(0.0, 0.95 * lower))
    elif regime == "undamped":
        ratio = draw(st.one_of(st.floats(0.05, 0.95), st.floats(1.05, 3.0)))
    else:  # overdamped: omega_n^2 - 2 n^2 < 0, no crossing below |k_n| = omega_n^2
        ratio = draw(st.one_of(st.floats(0.0, 0.95), st.floats(1.05, 3.0)))
    return ModeParameters(f, zeta, sign * ratio * wn2)
