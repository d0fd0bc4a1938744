"""The collocation residual and Jacobian of a coupled model's orbit problem (Q), and its monodromy operator, written
with the mesh's dense evaluation matrices and Kronecker products: the package's first implementation, kept as the
reference that the compiled assembly (squeal_delay.orbits.coupled_kernels) is tested against."""

import math

import numpy as np
import scipy.linalg

from squeal_delay.orbits.coupled_collocation import CoupledProblem, CoupledState


def _nonperiodic(M: np.ndarray, j: np.ndarray, m: int, n: int) -> np.ndarray:
    """Columns 0..n (n + 1) of a periodic evaluation matrix, a row of interval j taking its last node as n
    when the interval is the last one (where the periodic matrix wrapped it to column 0)."""
    out = np.zeros((M.shape[0], n + 1))
    out[:, :n] = M
    last = j == (n // m - 1)
    out[last, n] = M[last, 0]
    out[last, 0] = 0.0
    return out


def _kron_rows(mat: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """The matrix whose block (i, j) is ``mat[i, j] * blocks[i]``."""
    p, q = mat.shape
    n = blocks.shape[1]
    return np.einsum("ij,iab->iajb", mat, blocks).reshape(p * n, q * n)


def dense_residual(s: CoupledState, pr: CoupledProblem, jacobian: bool = True):
    """The residual of (Q)'s collocation equations, phase and amplitude conditions, and its Jacobian: columns for
    y (N n), v (N n) and the scalars in SCALARS order, from dense evaluation matrices and Kronecker products."""
    mesh, y, v, T, eps, tau, mu = s.mesh, s.y, s.v, s.period, s.eps, s.delay, s.friction
    N, n = y.shape
    k, d, a, b = pr.at(mu)
    _, _, E, D = mesh.collocation
    P, Pd = mesh.evaluation(mesh.collocation[0] - tau / T)
    Ey, Ev, Py = E @ y, E @ v, P @ y
    floors = -eps * pr.ratios
    gap_d = floors[None, :] - Py @ pr.normals.T  # (points, contacts): > 0 where the contact was open a delay ago
    gap = floors[None, :] - Ey @ pr.normals.T  # ... where it is open now
    hd, h = (gap_d > 0).astype(float), (gap > 0).astype(float)
    gd, g = hd * gap_d, h * gap
    Q = Py @ d.T + gd @ a + g @ b
    r1 = D @ y - Ev
    r2 = D @ v + T * (Ev @ pr.c.T) + T * T * (Ey @ k.T) - T * T * Q
    n1 = pr.normals[0]
    r = np.concatenate([r1.ravel(), r2.ravel(), [v[0] @ n1], [y[0] @ n1 - 1.0]])
    if not jacobian:
        return r, None
    npts = E.shape[0]
    eye = np.eye(n)
    d_eye, e_eye, e_c = np.kron(D, eye), np.kron(E, eye), np.kron(E, pr.c)
    # per point: d(Q)/d(y_d) = G_i and the instant terms' d/dy, as (points, n, n)
    G = np.broadcast_to(d, (npts, n, n)) - np.einsum("pc,ca,cb->pab", hd, a, pr.normals)
    Kp = np.broadcast_to(k, (npts, n, n)) + np.einsum("pc,ca,cb->pab", h, b, pr.normals)
    J = np.zeros((2 * npts * n + 2, 2 * N * n + 4))
    rows1, rows2 = slice(0, npts * n), slice(npts * n, 2 * npts * n)
    cy, cv = slice(0, N * n), slice(N * n, 2 * N * n)
    J[rows1, cy] = d_eye
    J[rows1, cv] = -e_eye
    J[rows2, cy] = T * T * (_kron_rows(E, Kp) - _kron_rows(P, G))
    J[rows2, cv] = d_eye + T * e_c
    Pdy = Pd @ y
    Gy = np.einsum("pab,pb->pa", G, Pdy)  # G_i y_u(u - tau / T)
    col = 2 * N * n
    J[rows2, col] = (Ev @ pr.c.T + 2 * T * (Ey @ k.T) - 2 * T * Q - tau * Gy).ravel()
    J[rows2, col + 1] = (T * T * ((hd * pr.ratios) @ a + (h * pr.ratios) @ b)).ravel()
    J[rows2, col + 2] = (T * Gy).ravel()
    J[rows2, col + 3] = (T * T * (Ey @ pr.k1.T - Py @ pr.d1.T - gd @ pr.a1 - g @ pr.b1)).ravel()
    J[2 * npts * n, N * n : N * n + n] = n1
    J[2 * npts * n + 1, :n] = n1
    return r, J


def dense_monodromy(s: CoupledState, pr: CoupledProblem) -> tuple[np.ndarray, np.ndarray]:
    """The discretized monodromy operator about the orbit ``s`` (module doc), and the time-shift eigenfunction's
    vector in its coordinates: z (n values) at the extended nodes that meet [-tau / T, 0], then z_u(0); from dense
    evaluation matrices and Kronecker products."""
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
    top_z = np.kron(Zd, eye)
    bot_z = T * T * (_kron_rows(Ze, Kp) - _kron_rows(Pext, G))
    top_zu = -np.kron(Ecol, eye)
    bot_zu = np.kron(Dcol, eye) + T * np.kron(Ecol, pr.c)
    new_z = (np.arange(K * N + 1, total)[:, None] * n + np.arange(n)[None, :]).ravel()
    hist_cols = (hist[:, None] * n + np.arange(n)[None, :]).ravel()
    A = np.block([[top_z[:, new_z], top_zu[:, n:]], [bot_z[:, new_z], bot_zu[:, n:]]])
    B = np.zeros((2 * npts * n, nh * n))
    B[: npts * n, : (nh - 1) * n] = top_z[:, hist_cols]
    B[npts * n :, : (nh - 1) * n] = bot_z[:, hist_cols]
    B[: npts * n, (nh - 1) * n :] = top_zu[:, :n]
    B[npts * n :, (nh - 1) * n :] = bot_zu[:, :n]
    sol = -scipy.linalg.solve(A, B)  # new z at nodes 1..N, then new z_u at nodes 1..N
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
