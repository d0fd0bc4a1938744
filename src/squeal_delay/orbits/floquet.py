"""Floquet multipliers of an orbit: the monodromy operator of the variational equation
``z'' + 2 n z' + omega_n^2 z = k_n H(t) z(t - tau)`` discretized by the orbit's own collocation (as DDE-BIFTOOL
does), and its eigenvalues.
"""

from __future__ import annotations

import numpy as np

from squeal_delay.orbits.collocation import _breaks, _kernel_basis, _State, kernels, scipy


def _monodromy(s: _State, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator of the variational equation about the orbit ``s`` (module
    docstring), and the vector of the time-shift eigenfunction w_u in its coordinates.

    Coordinates: z at the nodes of the mesh intervals, repeated periodically to the left, that meet
    [-tau / T, 0], then z_u(0). One period of collocation maps them to the same nodes shifted by one period
    (compiled: :func:`~squeal_delay.orbits.collocation_kernels.monodromy`)."""
    m = s.mesh.degree
    w, v = (np.ascontiguousarray(a, dtype=float) for a in (s.w, s.v))
    return kernels.monodromy(_breaks(s.mesh), m, _kernel_basis(m), w, v, s.scalars().astype(float), float(zeta))


#: Above this many history coordinates the multipliers come from ARPACK (the largest few), not a dense solve.
DENSE_EIG_MAX = 160


def _multipliers(s: _State, zeta: float) -> tuple[np.ndarray, int]:
    """Floquet multipliers, largest modulus first, and the index of the trivial one: the multiplier nearest the
    Rayleigh quotient of the time-shift eigenfunction (both are 1 in exact arithmetic)."""
    U, trivial = _monodromy(s, zeta)
    if len(U) <= DENSE_EIG_MAX:
        mu = scipy.linalg.eigvals(U, check_finite=False)
    else:
        try:
            mu = scipy.sparse.linalg.eigs(
                U, k=10, which="LM", tol=1e-14, return_eigenvectors=False, v0=np.ones(len(U)), maxiter=5000
            )
        except scipy.sparse.linalg.ArpackNoConvergence:  # clustered multipliers: the dense solve always works
            mu = scipy.linalg.eigvals(U, check_finite=False)
    mu = mu[np.argsort(-np.abs(mu), kind="stable")]
    rq = (trivial @ (U @ trivial)) / (trivial @ trivial)
    return mu, int(np.argmin(np.abs(mu - rq)))
