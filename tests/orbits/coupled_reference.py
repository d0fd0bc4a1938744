"""The collocation residual and Jacobian of a coupled model's orbit problem (Q), written with the mesh's dense
evaluation matrices and Kronecker products: the package's first implementation, kept as the reference that the
compiled assembly (squeal_delay.orbits.coupled_kernels) is tested against."""

import numpy as np

from squeal_delay.orbits.coupled_collocation import CoupledProblem, CoupledState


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
