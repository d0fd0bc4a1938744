"""Limit cycles of coupled modes (:mod:`squeal_delay.orbits.coupled_orbit` and its siblings), checked against what
does not come from the coupled collocation: the one-mode orbit solver for a model of one degree of freedom, long
runs of the time-domain engine (RK6 at a fine step) for the bundled Hoffmann model, which give the settled cycle,
the rate at which a run approaches it (the largest Floquet multiplier) and the delay past which runs grow without
bound (the band's edge), and the exact stability chart for where branches are born.
"""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from squeal_delay.errors import InputError
from squeal_delay.model.files import read_model_file
from squeal_delay.model.mode import PAPER_MODE
from squeal_delay.orbits.coupled_collocation import SCALARS, coupled_problem, residual, unknowns, with_unknowns
from squeal_delay.orbits.coupled_continuation import births_in_delay, delay_branches, friction_branches
from squeal_delay.orbits.coupled_guesses import run_orbit_state
from squeal_delay.orbits.coupled_orbit import coupled_periodic_orbit
from squeal_delay.orbits.coupled_points import point_of
from squeal_delay.orbits.orbit import periodic_orbit
from squeal_delay.simulation.coupled import coupled_simulate
from squeal_delay.simulation.inputs import ContactSeparation

ROOT = Path(__file__).resolve().parents[2]
HOFFMANN = ROOT / "config" / "coupled" / "hoffmann_2dof.yaml"
TAU = 1e-4  # the models sheet's run delay of the Hoffmann model


@pytest.fixture(scope="module")
def hoffmann():
    read = read_model_file(HOFFMANN)
    pr, mu = coupled_problem(read.model, read.contacts, read.friction)
    return read, pr, mu


@pytest.fixture(scope="module")
def hoffmann_orbit(hoffmann):
    read, pr, _ = hoffmann
    return coupled_periodic_orbit(read, TAU)


@pytest.fixture(scope="module")
def settled_run(hoffmann):
    """3 s of RK6 at 2.5 us from a displacement of twice the opening one: the cycle has settled to about 1e-10."""
    read = hoffmann[0]
    return coupled_simulate(read.model, TAU, 3.0, 2.5e-6, None, "rk6", contacts=read.contacts,
                            initial_displacement_m=np.array([0.0, 2e-5]))  # fmt: skip


def _cycle(t, x, level_dof, window_s):
    """Per DOF half the peak-to-peak over the last window, and the frequency of upward crossings of the mid level of
    one DOF (linear interpolation between steps)."""
    last = t > t[-1] - window_s
    amplitude = [0.5 * np.ptp(x[last, k]) for k in range(x.shape[1])]
    u = x[last, level_dof]
    f = u - 0.5 * (u.max() + u.min())
    up = np.flatnonzero((f[:-1] < 0) & (f[1:] >= 0))
    tt = t[last]
    tc = tt[up] - f[up] * (tt[up + 1] - tt[up]) / (f[up + 1] - f[up])
    return amplitude, (len(tc) - 1) / (tc[-1] - tc[0])


def test_the_jacobian_is_the_residuals_derivative(hoffmann):
    read, pr, mu = hoffmann
    s = run_orbit_state(read, TAU)
    r, J = residual(s, pr)
    x = unknowns(s, SCALARS)
    rng = np.random.default_rng(7)
    for scale in (1e-6, 1e-7):
        dx = scale * rng.standard_normal(len(x))
        r2, _ = residual(with_unknowns(s, SCALARS, x + dx), pr, jacobian=False)
        assert np.max(np.abs(r2 - r - J @ dx)) <= 1e-3 * np.max(np.abs(J @ dx))


def test_the_bundled_orbit_is_the_settled_simulation(hoffmann_orbit, settled_run):
    """The issue's bar: amplitude per DOF to 1e-4, frequency to 1e-5, the trivial multiplier within 1e-6 of 1."""
    o = hoffmann_orbit
    assert o.status == "orbit" and o.point.stable and o.unstable_roots == 2
    amplitude, freq = _cycle(settled_run.t_s, settled_run.x_m, 1, 0.05)
    for run_a, orbit_a in zip(amplitude, o.point.amplitude_m):
        assert abs(orbit_a - run_a) <= 1e-4 * run_a
    assert abs(o.point.freq_hz - freq) <= 1e-5 * freq
    assert o.point.trivial_multiplier_error <= 1e-6
    last = settled_run.t_s > settled_run.t_s[-1] - 19 / freq  # a whole number of periods
    assert o.point.x_max_m[1] == pytest.approx(settled_run.x_m[last, 1].max(), rel=1e-4)
    open_share = float(np.mean(settled_run.x_m[last, 1] < -1e-5))  # the belt opens at x2 < -N0 / kappa = -1e-5 m
    assert o.point.open_fraction[0] == pytest.approx(open_share, abs=1e-4)


def test_the_largest_multiplier_is_the_rate_at_which_a_run_approaches_the_orbit(hoffmann_orbit, settled_run):
    """The run's peak of x2 per period approaches the orbit's as mu_1^k: the ratio over 100 periods, taken where the
    deviation is well above round-off (0.3 .. 0.9 s, deviations of 3e-6 .. 1e-8 m)."""
    p = hoffmann_orbit.point
    dt = settled_run.t_s[1]
    u = settled_run.x_m[:, 1]
    ks = range(int(0.3 / p.period_s), int(0.9 / p.period_s))
    peaks = np.array([u[int(k * p.period_s / dt) : int((k + 1) * p.period_s / dt)].max() for k in ks])
    dev = p.x_max_m[1] - peaks
    assert np.all(dev > 0)
    rate = np.median((dev[100:] / dev[:-100]) ** 0.01)
    assert rate == pytest.approx(p.floquet_max_abs, abs=2e-4)


def test_one_degree_of_freedom_is_the_one_mode_orbit(tmp_path):
    """The paper's mode with its contact (N0 = 50 N, mu = 0.3, m = 0.1 kg) written as a model file of one DOF, per
    unit modal mass: kappa = k_n / mu, N0' = N0 / m, the spring outside the modal model."""
    mu, kn = 0.3, PAPER_MODE.coupling_per_s2
    wn = PAPER_MODE.natural_frequency_rad_s
    model = {"dof_names": ["mode"], "mass_kg": 1.0, "damping_N_s_per_m": 2 * PAPER_MODE.damping_rate_1_s,
             "stiffness_N_per_m": wn * wn,
             "friction": {"coupling_N_per_m": kn / mu, "coefficient": mu, "delayed_fraction": 1.0},
             "contacts": [{"name": "pad", "normal": "mode", "tangential": "mode", "stiffness_N_per_m": kn / mu,
                           "preload_N": 50.0 / 0.1, "spring_in_stiffness": False}]}  # fmt: skip
    (tmp_path / "mode.yaml").write_text(yaml.safe_dump(model))
    coupled = coupled_periodic_orbit(read_model_file(tmp_path / "mode.yaml"), 3e-4).point
    one = periodic_orbit(PAPER_MODE, 3e-4, ContactSeparation(50.0, mu, 0.1)).point
    assert coupled.freq_hz == pytest.approx(one.freq_hz, rel=1e-9)
    assert coupled.x_max_m[0] == pytest.approx(one.x_max_m, rel=1e-7)
    assert coupled.x_min_m[0] == pytest.approx(one.x_min_m, rel=1e-7)
    assert coupled.open_fraction[0] == pytest.approx(one.open_fraction, abs=1e-7)
    assert coupled.floquet_max_abs == pytest.approx(one.floquet_max_abs, abs=1e-7)


@pytest.fixture(scope="module")
def through_branch(hoffmann):
    """The delay branch through the run's orbit at 0.1 ms, from 25 us to its edge."""
    read = hoffmann[0]
    branches = delay_branches(read, 5e-5, 2e-4, through_s=TAU)
    return [b for b in branches if b.birth is None][0]


@pytest.mark.slow
def test_the_band_edge_is_where_runs_stop_settling(hoffmann, through_branch):
    """Below the branch's edge a long run settles on the branch's orbit; past it the run grows without bound."""
    read, pr, _ = hoffmann
    (edge,) = [e for e in through_branch.edges if e.delay_s > TAU]
    assert 1.5 * TAU < edge.delay_s < 3 * TAU and edge.eps == 0.0
    assert all(p.stable for p in through_branch.points if TAU <= p.delay_s < 0.99 * edge.delay_s)
    below = coupled_periodic_orbit(read, 0.9 * edge.delay_s).point
    run = coupled_simulate(read.model, 0.9 * edge.delay_s, 12.0, 5e-6, None, "rk6", contacts=read.contacts,
                           initial_displacement_m=np.array([0.0, 2e-5]))  # fmt: skip
    amplitude, _ = _cycle(run.t_s, run.x_m, 1, 0.05)
    assert amplitude[1] == pytest.approx(below.amplitude_m[1], rel=1e-3)
    run = coupled_simulate(read.model, 1.05 * edge.delay_s, 12.0, 5e-6, None, "rk6", contacts=read.contacts,
                           initial_displacement_m=np.array([0.0, 2e-5]))  # fmt: skip
    x2 = np.abs(run.x_m[:, 1])
    half = len(x2) // 2
    assert x2[half:].max() > 10 * x2[:half].max() > 10 * below.amplitude_m[1]


def test_branches_are_born_at_the_exact_crossings_with_their_frequency(hoffmann):
    read = hoffmann[0]
    births = births_in_delay(read.model, 3e-4)
    branches = delay_branches(read, 5e-6, 2e-4)
    born = [b for b in branches if b.birth is not None]
    assert [b.birth for b in born] == [t for t, _ in births]
    for b, (tau, omega) in zip(born, births):
        first = b.points[0]
        assert first.delay_s == pytest.approx(tau, rel=0.05)
        assert first.freq_hz == pytest.approx(omega / (2 * math.pi), rel=1e-3)
        assert max(first.open_fraction) < 0.05  # the contact just opens at the birth


@pytest.mark.slow
def test_the_friction_branch_holds_the_files_orbit_and_folds_once(hoffmann, hoffmann_orbit):
    read = hoffmann[0]
    (branch,) = friction_branches(read, TAU, 0.0, 0.6)
    at = [p for p in branch.points if p.friction_coefficient == 0.3]
    assert len(at) == 1 and at[0].freq_hz == pytest.approx(hoffmann_orbit.point.freq_hz, rel=1e-10)
    mus = np.array([p.friction_coefficient for p in branch.points])
    turns = np.flatnonzero(np.diff(np.sign(np.diff(mus))) != 0)
    assert len(turns) == 1 and len(branch.changes) == 1  # the fold where the stable branch turns back
    assert branch.changes[0].friction_coefficient == pytest.approx(mus[turns[0] + 1], abs=5e-3)
    assert branch.begins == "birth" and branch.end == "range"


def test_bad_arguments_are_refused_by_name(hoffmann, tmp_path):
    read = hoffmann[0]
    for bad in (0.0, -1e-4, math.inf, math.nan):
        with pytest.raises(InputError) as err:
            coupled_periodic_orbit(read, bad)
        assert err.value.parameter == "delay_s"
    with pytest.raises(InputError, match="periods") as err:
        coupled_periodic_orbit(read, 1.0)
    with pytest.raises(InputError) as err:
        friction_branches(read, TAU, 0.4, 0.6)
    assert "own mu" in str(err.value)
    with pytest.raises(InputError) as err:
        coupled_problem(read.model, ())
    assert err.value.parameter == "contacts"


TWO_PADS = {
    "dof_names": ["slide", "inner", "outer"],
    "mass_kg": np.diag([1.0, 0.8, 0.9]).tolist(),
    "damping_N_s_per_m": np.diag([20.0, 18.0, 22.0]).tolist(),
    "stiffness_N_per_m": [[1.2e7, 1.5e6, 1.0e6], [1.5e6, 1.3e7, 0.0], [1.0e6, 0.0, 1.6e7]],
    "friction": {"coupling_N_per_m": [[0.0, 1e7, 8e6], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], "coefficient": 0.35,
                 "delayed_fraction": 0.6},
    "contacts": [{"name": "inner", "normal": "inner", "tangential": "slide", "stiffness_N_per_m": 1e7,
                  "preload_N": 100.0},
                 {"name": "outer", "normal": "outer", "tangential": "slide", "stiffness_N_per_m": 8e6,
                  "preload_N": 60.0}],
}  # fmt: skip


@pytest.fixture(scope="module")
def two_pads(tmp_path_factory):
    """A slider between two pads of their own stiffness and preload (a user's model, flutter-unstable without delay)."""
    path = tmp_path_factory.mktemp("two") / "two.yaml"
    path.write_text(yaml.safe_dump(TWO_PADS))
    return read_model_file(path)


def test_an_unstable_orbit_that_a_run_passes_is_said_unstable_and_the_run_grows(two_pads):
    """At 0.1 ms a run lingers near an orbit whose largest multiplier is 1.0003 (it looks settled for a while), then
    grows without bound: the orbit is returned as unstable, and the run past it passes 1 m."""
    orbit = coupled_periodic_orbit(two_pads, 1e-4)
    p = orbit.point
    assert orbit.status == "orbit" and not p.stable and 1.0 < p.floquet_max_abs < 1.01
    assert p.open_fraction[0] > 0.5 and p.open_fraction[1] == 0.0
    run = coupled_simulate(two_pads.model, 1e-4, 12.0, 1e-5, None, "rk6", contacts=two_pads.contacts,
                           initial_displacement_m=np.array([0.0, 2e-5, 0.0]))  # fmt: skip
    early = run.t_s < 2.0
    assert np.abs(run.x_m[early, 1]).max() < 3 * abs(p.x_min_m[1])  # near the orbit for two seconds
    assert not np.all(np.abs(run.x_m[~early]) < 1.0)  # then away without bound (or past the floats)


@pytest.mark.slow
def test_an_orbit_that_opens_both_contacts_is_found_on_a_branch(two_pads):
    """At 1 ms no run settles (each grows without bound); the branches born at the crossings give the orbit, on
    which both pads open, and its Jacobian is the residual's derivative with both contacts' terms switched on."""
    from squeal_delay.orbits.coupled_continuation import orbit_at_delay

    assert run_orbit_state(two_pads, 1e-3) is None
    s = orbit_at_delay(two_pads, 1e-3)
    pr, _ = coupled_problem(two_pads.model, two_pads.contacts, two_pads.friction)
    assert min(point_of(s, pr).open_fraction) > 0.3
    r, J = residual(s, pr)
    x = unknowns(s, SCALARS)
    dx = 1e-7 * np.random.default_rng(3).standard_normal(len(x))
    r2, _ = residual(with_unknowns(s, SCALARS, x + dx), pr, jacobian=False)
    assert np.max(np.abs(r2 - r - J @ dx)) <= 1e-3 * np.max(np.abs(J @ dx))
