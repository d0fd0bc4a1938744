"""The batched kernel of the coupled maps (squeal_delay.simulation.coupled_batched) against what it must equal:

- every lane's run is ``coupled_simulate``'s run (with the generated worker and with the loop worker): the
  statistics it keeps (each degree of freedom's peak over the
  last window, each contact's open share, the pitch, the peak up to the bound) recomputed here from that engine's
  dense output, on a 3-DOF model with two contacts and on the bundled Hoffmann model, with more runs than lanes,
  on one thread and on two;
- for one degree of freedom, today's one-mode summaries (``simulate_summaries``), a kernel written apart.
"""

import dataclasses
import math

import numpy as np
import pytest

from squeal_delay.model.coupled import CoupledModel
from squeal_delay.model.files import read_model_file
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.simulation.coupled import Contact, ForcePulse, contact_rows, coupled_simulate
from squeal_delay.simulation.coupled_batched import coupled_summaries_batched
from squeal_delay.simulation.inputs import Excitation
from squeal_delay.simulation.kernels import LANES
from squeal_delay.simulation.simulate import simulate_summaries

DT = 5e-6
START, WIDTH = 0.002, 1e-4


def three_dof(mu: float):
    """Three masses on springs, two contacts: one pressing x3 with friction along x1, one pressing x2 with friction
    along x3; each contact's spring and the linearized friction in K and D (half the friction delayed)."""
    m = np.diag([1.0, 0.8, 1.2])
    k0 = np.array([[9e6, 1e6, 0.0], [1e6, 6e6, 5e5], [0.0, 5e5, 8e6]])
    c = 0.00002 * k0 + np.diag([10.0, 10.0, 10.0])
    contacts = (
        Contact((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), 4e6, 60.0, mu, 0.5, True, "a"),
        Contact((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), 3e6, 40.0, mu, 0.5, True, "b"),
    )
    k, d = k0.copy(), np.zeros((3, 3))
    for ct in contacts:
        kappa, nrm, tan = ct.stiffness_N_per_m, np.array(ct.normal), np.array(ct.tangential)
        k += kappa * np.outer(nrm, nrm) - (1 - ct.delayed_fraction) * mu * kappa * np.outer(tan, nrm)
        d += ct.delayed_fraction * mu * kappa * np.outer(tan, nrm)
    return CoupledModel(m, c, k, d, ("x1", "x2", "x3")), contacts


def hoffmann(mu: float):
    f = read_model_file("config/coupled/hoffmann_2dof.yaml")
    return f.friction.at(mu), tuple(dataclasses.replace(c, friction_coefficient=mu) for c in f.contacts)


def batch(cells, dof, max_steps, bound):
    """The kernel's run arrays for cells (model, contacts, delay) driven on degree of freedom ``dof``."""
    runs = {k: [] for k in ("cm", "km", "dm", "bvec", "normals", "delayed_dir", "instant_dir", "spring_dir", "u_floor")}
    for model, contacts, _ in cells:
        cm, km, dm = model._per_mass
        rows, u_floor = contact_rows(model, contacts)
        for key, value in zip(runs, (cm, km, dm, np.linalg.inv(model.mass_kg)[:, dof], rows["normal"],
                                     rows["delayed"], rows["instant"], rows["spring"], u_floor)):  # fmt: skip
            runs[key].append(value)
    runs = {k: np.array(v) for k, v in runs.items()}
    runs.update(
        max_steps=np.full(len(cells), max_steps), delay_s=np.array([c[2] for c in cells]),
        amp=np.full(len(cells), 100.0), bound_m=np.full(len(cells), bound),
    )  # fmt: skip
    return runs


def reference(model, contacts, delay, dof, out_row, window):
    """The statistics recomputed from coupled_simulate's dense output of the run the kernel ran."""
    status, steps = int(out_row[0]), int(round(out_row[3] / DT))
    run = coupled_simulate(model, delay, steps * DT, DT, ForcePulse(dof, 100.0, START, WIDTH), contacts=contacts)
    assert len(run.t_s) == steps + 1
    x = run.x_m
    if status == 2:
        return status, np.abs(x).max(axis=0), None, None
    last = slice(steps - window + 1, steps + 1)
    amp = np.abs(x[last]).max(axis=0)
    u = x[last] @ np.array([c.normal for c in contacts]).T
    floors = np.array([-c.preload_N / c.stiffness_N_per_m for c in contacts])
    open_share = np.mean(u < floors, axis=0)
    top = int(np.argmax(amp))
    before = x[steps - 2 * window + 1 : steps - window + 1, top]
    level = 0.5 * (max(before.max(), 0.0) + min(before.min(), 0.0))
    k = np.arange(steps - window + 1, steps + 1)
    xp, xi = x[k - 1, top], x[k, top]
    up = (xp < level) & (xi >= level)
    tc = (k[up] - 1) * DT + DT * (level - xp[up]) / (xi[up] - xp[up])
    freq = (len(tc) - 1) / (tc[-1] - tc[0]) if len(tc) >= 2 else math.nan
    return status, amp, open_share, freq


@pytest.mark.parametrize("threads, kernel", [(1, "generated"), (2, "generated"), (2, "loops")])
def test_every_lane_is_coupled_simulates_run(threads, kernel):
    window = 2000  # 10 ms
    cells = [(*three_dof(mu), tau) for mu in (0.3, 0.5, 0.7) for tau in (1e-4, 2.5e-4, 4e-4)]
    cells += [(*hoffmann(mu), tau) for mu in (0.25, 0.35) for tau in (1e-4, 3e-4)]
    cells = cells[:9] * 2 + cells[:9]  # 27 runs: more than the lanes, so lanes are refilled
    assert len(cells) > LANES
    runs = batch(cells[:27], 2, 40000, 5e-4)
    out, amp, open_share = coupled_summaries_batched(runs, DT, START, WIDTH, window, 1e-3, threads, kernel=kernel)
    assert set(np.unique(out[:, 0]).astype(int)) >= {2, 4} or set(np.unique(out[:, 0]).astype(int)) >= {1, 2}
    for k in (0, 4, 8, 13, 26):
        model, contacts, tau = cells[k]
        status, ref_amp, ref_open, ref_freq = reference(model, contacts, tau, 2, out[k], window)
        assert np.array_equal(amp[k], ref_amp), (k, amp[k], ref_amp)
        if status == 2:
            assert np.all(np.isnan(open_share[k])) and out[k, 4] == ref_amp.max()
        else:
            assert np.array_equal(open_share[k], ref_open)
            assert out[k, 1] == pytest.approx(ref_freq, rel=1e-12, nan_ok=True)
    # the same cell gives the same row wherever and whenever a lane ran it
    assert np.array_equal(out[:9], out[9:18], equal_nan=True) and np.array_equal(amp[:9], amp[18:], equal_nan=True)


def test_hoffmann_cells_and_the_bound():
    window = 4000  # 20 ms, about 8 cycles
    cells = [(*hoffmann(mu), tau) for mu in (0.2, 0.3) for tau in (1e-4, 3e-4, 5e-4)]
    runs = batch(cells, 1, 160000, 1e-3)
    out, amp, open_share = coupled_summaries_batched(runs, DT, START, WIDTH, window, 1e-3)
    statuses = out[:, 0].astype(int)
    assert 2 in statuses and (1 in statuses or 4 in statuses)
    for k, (model, contacts, tau) in enumerate(cells):
        status, ref_amp, ref_open, ref_freq = reference(model, contacts, tau, 1, out[k], window)
        assert np.array_equal(amp[k], ref_amp)
        if status == 2:
            assert ref_amp.max() > 1e-3 and out[k, 4] == ref_amp.max()  # stopped at the step that passed the bound
        else:
            assert np.array_equal(open_share[k], ref_open) and 0 < open_share[k, 0] < 1
            assert out[k, 1] == pytest.approx(ref_freq, rel=1e-12)


def test_one_degree_of_freedom_is_todays_one_mode_summaries():
    """The paper's mode per unit mass with its contact (spring outside the modal model): the one-mode summaries'
    kernel, written apart, gives the same status, amplitude and time; the pitch by zero crossings there, by the
    previous window's mid level here, agrees on a settled cycle."""
    mode, mu, n0 = ModeParameters(1500.0, 0.005, 3.0e7), 0.3, 50.0
    delays = np.array([1e-4, 2e-4, 3e-4, 5e-4, 7e-4])
    wn2 = (2 * math.pi * 1500.0) ** 2
    model = CoupledModel(np.eye(1), [[2 * 0.005 * math.sqrt(wn2)]], [[wn2]], [[3.0e7]])
    kappa = 3.0e7 / mu  # per unit mass: k_n = mu kappa
    contacts = (Contact((1.0,), (1.0,), kappa, n0, mu, 1.0, False),)
    window = 1000
    cells = [(model, contacts, float(t)) for t in delays]
    runs = batch(cells, 0, 60000, 100 * n0 / kappa)
    runs["amp"][:] = 100.0
    out, amp, _ = coupled_summaries_batched(runs, 1e-5, START, WIDTH, window, 1e-3)
    floor = -mu * n0  # -mu N0 / m with m = 1
    one = simulate_summaries(
        _repeat(mode, len(delays)),
        np.full(len(delays), floor), delays, np.full(len(delays), 0.6), 1e-5, Excitation(100.0, START, WIDTH),
        np.full(len(delays), 100 * n0 / kappa), window * 1e-5, 1e-3, kernel="scalar",
    )  # fmt: skip
    assert np.array_equal(out[:, 0].astype(int), one["status"].astype(int))
    decayed = one["status"] == 3  # there the one-mode table gives the run's peak, this kernel its last window's
    assert decayed.any() and np.all(amp[decayed, 0] < 1e-9 * out[decayed, 4])
    assert np.allclose(np.where(decayed, out[:, 4], amp[:, 0]), one["amplitude_m"], rtol=1e-9, atol=0)
    assert np.allclose(out[:, 3], one["t_end_s"], rtol=1e-12)
    settled = one["status"] == 1
    assert settled.any()
    assert np.allclose(out[settled, 1], one["freq_hz"][settled], rtol=1e-3)


def _repeat(mode, count):
    a = ModeArrays.of(mode)
    return ModeArrays(
        np.full(count, a.omega_n_sq[0]), np.full(count, a.damping_rate_1_s[0]), np.full(count, a.coupling_per_s2[0])
    )
