"""Floquet multipliers of an orbit of a model of n degrees of freedom (:mod:`.coupled_collocation`): the monodromy
operator of the variational equation about the orbit,

``z_uu + T c z_u + T^2 K(u) z = T^2 G(u) z(u - tau / T)``,

with K(u) = k + sum_c h_c(u) b_c n_c^T and G(u) = d - sum_c hd_c(u) a_c n_c^T (h_c, hd_c: 1 where contact c is open
now or was a delay ago), discretized by the orbit's own collocation as for one mode
(:mod:`squeal_delay.orbits.floquet`, after DDE-BIFTOOL), and its eigenvalues.
"""

from __future__ import annotations

import numpy as np

from squeal_delay.orbits.collocation import _breaks, _kernel_basis, scipy
from squeal_delay.orbits.coupled_collocation import CoupledProblem, CoupledState, coupled_kernels

#: Above this many history coordinates the multipliers come from ARPACK (the largest few), not a dense solve.
DENSE_EIG_MAX = 400


def monodromy(s: CoupledState, pr: CoupledProblem) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator about the orbit ``s`` (module doc), and the time-shift eigenfunction's
    vector in its coordinates: z (n values) at the extended nodes that meet [-tau / T, 0], then z_u(0) (compiled:
    :func:`~squeal_delay.orbits.coupled_kernels.coupled_monodromy`)."""
    m = s.mesh.degree
    k, d, a, b = pr.at(s.friction)
    mats = tuple(np.ascontiguousarray(x, dtype=float) for x in (k, d, a, b, pr.c, pr.normals, pr.ratios))
    y, v = (np.ascontiguousarray(x, dtype=float) for x in (s.y, s.v))
    scalars = np.array([s.period, s.eps, s.delay, s.friction], dtype=float)
    return coupled_kernels.coupled_monodromy(_breaks(s.mesh), m, _kernel_basis(m), y, v, scalars, mats)


def multipliers(s: CoupledState, pr: CoupledProblem) -> tuple[np.ndarray, int]:
    """Floquet multipliers, largest modulus first, and the index of the trivial one: the multiplier nearest the
    Rayleigh quotient of the time-shift eigenfunction (both are 1 in exact arithmetic)."""
    U, trivial = monodromy(s, pr)
    if len(U) <= DENSE_EIG_MAX:
        mu = scipy.linalg.eigvals(U, check_finite=False)
    else:
        try:
            mu = scipy.sparse.linalg.eigs(
                U, k=12, which="LM", tol=1e-14, return_eigenvectors=False, v0=np.ones(len(U)), maxiter=5000
            )
        except scipy.sparse.linalg.ArpackNoConvergence:
            mu = scipy.linalg.eigvals(U, check_finite=False)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    rq = (trivial @ (U @ trivial)) / (trivial @ trivial)
    return mu, int(np.argmin(np.abs(mu - rq)))
