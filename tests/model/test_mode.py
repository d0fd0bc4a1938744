"""Eq. (1), (2), (4): the mode parameters and the characteristic function."""

import math

import numpy as np
import pytest

from squeal_delay.model.mode import PAPER_MODE, ModeParameters, characteristic_function, root_velocity
from squeal_delay.stability.spectrum import newton_refine


def test_paper_mode_is_sec_3_1_example():
    assert PAPER_MODE.natural_frequency_rad_s == pytest.approx(2 * math.pi * 1500, rel=1e-15)
    assert PAPER_MODE.damping_rate_1_s == pytest.approx(0.005 * 2 * math.pi * 1500, rel=1e-15)
    assert PAPER_MODE.coupling_per_s2 == 3e7


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"natural_frequency_hz": 0.0}, "natural_frequency_hz"),
        ({"natural_frequency_hz": -5.0}, "natural_frequency_hz"),
        ({"damping_ratio": -0.1}, "damping_ratio"),
        ({"damping_ratio": float("nan")}, "damping_ratio"),
        ({"coupling_per_s2": float("inf")}, "coupling_per_s2"),
        ({"coupling_per_s2": "abc"}, "coupling_per_s2"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, field):
    args = {"natural_frequency_hz": 1500.0, "damping_ratio": 0.005, "coupling_per_s2": 3e7} | kwargs
    with pytest.raises(ValueError, match=field):
        ModeParameters(**args)


def test_delay_free_limit_is_the_polynomial():
    s = np.array([1.0 + 2.0j, -3.0, 100j])
    wn = PAPER_MODE.natural_frequency_rad_s
    n = PAPER_MODE.damping_rate_1_s
    expected = s**2 + 2 * n * s + wn**2 - 3e7
    np.testing.assert_allclose(characteristic_function(s, 0.0, PAPER_MODE), expected, rtol=1e-15)


@pytest.mark.parametrize("tau", [0.0002, 0.0005, 0.0012])
def test_eq4_matches_the_root_tracked_numerically(tau):
    """ds/dtau of Eq. (4) against a central difference of the Newton-tracked root."""
    root = newton_refine(0 + 1.05e4j, PAPER_MODE, tau).value
    h = 1e-9
    up = newton_refine(root, PAPER_MODE, tau + h).value
    down = newton_refine(root, PAPER_MODE, tau - h).value
    numeric = (up - down) / (2 * h)
    analytic = complex(root_velocity(root, tau, PAPER_MODE))
    assert abs(numeric - analytic) <= 1e-5 * abs(analytic)


def test_a_natural_frequency_below_the_floor_is_refused():
    """Below 1e-3 Hz omega_n^4 nears underflow; at 1e-200 Hz it is 0 and the analysis called the mode a double
    root with no stable interval, although with k_n = 0 it is stable at every delay."""
    from squeal_delay.errors import InputError
    from squeal_delay.model.mode import MIN_NATURAL_FREQUENCY_HZ
    from squeal_delay.stability.direct import analyse

    assert (2 * math.pi * 1e-200) ** 4 == 0.0  # the underflow the floor keeps away
    with pytest.raises(InputError) as caught:
        ModeParameters(1e-200, 0.005, 0.0)
    assert caught.value.parameter == "natural_frequency_hz"
    lowest = analyse(ModeParameters(MIN_NATURAL_FREQUENCY_HZ, 0.005, 0.0), 0.01)
    assert len(lowest.crossings) == 0 and lowest.unstable_at_zero_delay == 0
    assert not lowest.zero_root and lowest.regime != "double_root"
