"""The compiled assembly of a coupled model's collocation system (squeal_delay.orbits.coupled_kernels) against the
dense-matrix reference (tests/orbits/coupled_reference.py): the residual and the Jacobian, entry by entry, on even
and uneven meshes, with the contacts opening over part of the period and closed throughout, for the bundled
Hoffmann model (two degrees of freedom, one contact) and a model of three degrees of freedom with two contacts.
"""

from pathlib import Path

import numpy as np
import pytest
from coupled_reference import dense_monodromy, dense_residual

from squeal_delay.model.files import read_model_file
from squeal_delay.orbits.collocation import INTERVALS, _Mesh
from squeal_delay.orbits.coupled_collocation import CoupledState, coupled_problem, residual
from squeal_delay.orbits.coupled_floquet import monodromy

ROOT = Path(__file__).resolve().parents[2]


def _mesh(intervals, seed):
    if seed is None:
        return _Mesh(np.linspace(0.0, 1.0, intervals + 1))
    gaps = np.random.default_rng(seed).uniform(0.5, 1.5, intervals)
    return _Mesh(np.concatenate([[0.0], np.cumsum(gaps) / gaps.sum()]))


def _state(pr, mesh, eps, mu, seed=0, delay=2.3):
    """Sinusoids of random phase per degree of freedom (the first contact's normal displacement 1 at u = 0)."""
    rng = np.random.default_rng(seed)
    u = mesh.nodes
    n = pr.dof
    phase = rng.uniform(0, 2 * np.pi, n)
    y = np.cos(2 * np.pi * u[:, None] + phase[None, :]) * rng.uniform(0.5, 1.5, n)
    v = -2 * np.pi * np.sin(2 * np.pi * u[:, None] + phase[None, :]) * rng.uniform(0.5, 1.5, n)
    return CoupledState(mesh, y, v, 6.1, eps, delay, mu)


HOFFMANN = ROOT / "config" / "coupled" / "hoffmann_2dof.yaml"


@pytest.fixture(scope="module")
def hoffmann():
    read = read_model_file(HOFFMANN)
    return coupled_problem(read.model, read.contacts, read.friction)


@pytest.fixture(scope="module")
def two_contacts(tmp_path_factory):
    """The Hoffmann model with a second contact, normal along x1 (its friction added to the coupling matrix, as
    the model file requires), edited from the bundled file's text."""
    import yaml

    data = yaml.safe_load(HOFFMANN.read_text())
    data["contacts"].append(
        {"name": "pad", "normal": "tangential", "tangential": "normal", "stiffness_N_per_m": 5e6, "preload_N": 50.0}
    )
    data["friction"]["coupling_N_per_m"][1][0] = 5e6
    path = tmp_path_factory.mktemp("model") / "two_contacts.yaml"
    path.write_text(yaml.safe_dump(data))
    read = read_model_file(path)
    assert len(read.contacts) == 2
    return coupled_problem(read.model, read.contacts, read.friction)


@pytest.mark.parametrize("model", ["hoffmann", "two_contacts"])
@pytest.mark.parametrize("seed", [None, 3])
@pytest.mark.parametrize("eps", [0.3, 50.0])  # the contact opening over part of the period; closed throughout
def test_the_compiled_residual_and_jacobian_are_the_dense_ones(request, model, seed, eps):
    pr, mu = request.getfixturevalue(model)
    s = _state(pr, _mesh(INTERVALS + 3, seed), eps, mu)
    r0, J0 = dense_residual(s, pr)
    r1, J1 = residual(s, pr)
    np.testing.assert_allclose(r1, r0, rtol=0, atol=1e-11 * np.max(np.abs(r0)))
    np.testing.assert_allclose(J1, J0, rtol=0, atol=1e-11 * np.max(np.abs(J0)))
    r2, none = residual(s, pr, jacobian=False)
    assert none is None and np.array_equal(r2, r1)


@pytest.mark.parametrize("model", ["hoffmann", "two_contacts"])
@pytest.mark.parametrize("delay", [2.3, 8.0])  # a delay of 0.38 and of 1.31 periods (history over two periods)
@pytest.mark.parametrize("eps", [0.3, 50.0])
def test_the_compiled_monodromy_operator_is_the_dense_one(request, model, delay, eps):
    pr, mu = request.getfixturevalue(model)
    s = _state(pr, _mesh(INTERVALS + 3, 5), eps, mu, delay=delay)
    U0, t0 = dense_monodromy(s, pr)
    U1, t1 = monodromy(s, pr)
    assert U1.shape == U0.shape
    np.testing.assert_allclose(U1, U0, rtol=0, atol=1e-10 * np.max(np.abs(U0)))
    np.testing.assert_allclose(t1, t0, rtol=0, atol=1e-12 * np.max(np.abs(t0)))


@pytest.mark.parametrize("model", ["hoffmann", "two_contacts"])
def test_the_open_case_opens_every_contact_over_part_of_the_period(request, model):
    """The open case above is not vacuous: each contact is open at some Gauss points and closed at others."""
    pr, mu = request.getfixturevalue(model)
    s = _state(pr, _mesh(INTERVALS + 3, 3), 0.3, mu)
    _, _, E, _ = s.mesh.collocation
    gap = -s.eps * pr.ratios[None, :] - (E @ s.y) @ pr.normals.T
    opened = np.count_nonzero(gap > 0, axis=0)
    assert np.all(opened > 0) and np.all(opened < len(gap))
