"""Floquet multipliers of an orbit of a model of n degrees of freedom (:mod:`.coupled_collocation`): the monodromy
operator of the variational equation about the orbit,

``z_uu + T c z_u + T^2 K(u) z = T^2 G(u) z(u - tau / T)``,

with K(u) = k + sum_c h_c(u) b_c n_c^T and G(u) = d - sum_c hd_c(u) a_c n_c^T (h_c, hd_c: 1 where contact c is open
now or was a delay ago), discretized by the orbit's own collocation as for one mode
(:mod:`squeal_delay.orbits.floquet`, after DDE-BIFTOOL), and its eigenvalues.
"""

from __future__ import annotations

import math

import numpy as np

from squeal_delay.orbits.collocation import _lu_solve, scipy
from squeal_delay.orbits.coupled_collocation import CoupledProblem, CoupledState, _kron_rows, kron
from squeal_delay.orbits.floquet import _nonperiodic

#: Above this many history coordinates the multipliers come from ARPACK (the largest few), not a dense solve.
DENSE_EIG_MAX = 400


def monodromy(s: CoupledState, pr: CoupledProblem) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator about the orbit ``s`` (module doc), and the time-shift eigenfunction's
    vector in its coordinates: z (n values) at the extended nodes that meet [-tau / T, 0], then z_u(0)."""
    mesh = s.mesh
    N, m = mesh.size, mesh.degree
    n = pr.dof
    eye = np.eye(n)
    shift = s.delay / s.period
    K = int(math.ceil(shift - 1e-14))
    T = s.period
    k, d, a, b = pr.at(s.friction)
    first_interval = int(np.searchsorted(mesh.breaks, (-shift) % 1.0, side="right") - 1) if K else 0
    hist = np.arange(first_interval * m, K * N + 1)  # extended nodes of the history (the last is u = 0)
    nh = len(hist) + 1
    c, j, E, D = mesh.collocation
    Ecol, Dcol = _nonperiodic(E, j, m, N), _nonperiodic(D, j, m, N)
    dpts = c - shift
    period_of = np.floor(dpts).astype(int)
    P, _ = mesh.evaluation(dpts - period_of)
    jd = np.clip(np.searchsorted(mesh.breaks, dpts - period_of, side="right") - 1, 0, mesh.intervals - 1)
    Pcol = _nonperiodic(P, jd, m, N)
    floors = -s.eps * pr.ratios
    hd = (floors[None, :] - (P @ s.y) @ pr.normals.T > 0).astype(float)
    h = (floors[None, :] - (E @ s.y) @ pr.normals.T > 0).astype(float)
    npts = len(c)
    G = np.broadcast_to(d, (npts, n, n)) - np.einsum("pc,ca,cb->pab", hd, a, pr.normals)
    Kp = np.broadcast_to(k, (npts, n, n)) + np.einsum("pc,ca,cb->pab", h, b, pr.normals)
    total = (K + 1) * N + 1
    Pext = np.zeros((npts, total))
    for p in np.unique(period_of):
        rows = period_of == p
        base = (p + K) * N
        Pext[rows, base : base + N + 1] += Pcol[rows]
    Zd = np.zeros((npts, total))
    Zd[:, K * N : K * N + N + 1] = Dcol
    Ze = np.zeros((npts, total))
    Ze[:, K * N : K * N + N + 1] = Ecol
    top_z = kron(Zd, eye)
    bot_z = T * T * (_kron_rows(Ze, Kp) - _kron_rows(Pext, G))
    top_zu = -kron(Ecol, eye)
    bot_zu = kron(Dcol, eye) + T * kron(Ecol, pr.c)
    new_z = (np.arange(K * N + 1, total)[:, None] * n + np.arange(n)[None, :]).ravel()
    hist_cols = (hist[:, None] * n + np.arange(n)[None, :]).ravel()
    A = np.block([[top_z[:, new_z], top_zu[:, n:]], [bot_z[:, new_z], bot_zu[:, n:]]])
    B = np.zeros((2 * npts * n, nh * n))
    B[: npts * n, : (nh - 1) * n] = top_z[:, hist_cols]
    B[npts * n :, : (nh - 1) * n] = bot_z[:, hist_cols]
    B[: npts * n, (nh - 1) * n :] = top_zu[:, :n]
    B[npts * n :, (nh - 1) * n :] = bot_zu[:, :n]
    sol = -_lu_solve(A, B)  # new z at nodes 1..N, then new z_u at nodes 1..N
    U = np.zeros((nh * n, nh * n))
    for r, e in enumerate(hist):
        later = e + N
        if later <= K * N:
            q = int(np.searchsorted(hist, later))
            U[r * n : (r + 1) * n, q * n : (q + 1) * n] = eye
        else:
            i = later - K * N - 1
            U[r * n : (r + 1) * n] = sol[i * n : (i + 1) * n]
    U[(nh - 1) * n :] = sol[(2 * N - 1) * n : 2 * N * n]
    _, dv = mesh.evaluation(np.array([0.0]), np.array([0]))
    trivial = np.concatenate([s.v[hist % N].ravel(), dv[0] @ s.v])
    return U, trivial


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
