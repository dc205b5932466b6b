#!/usr/bin/python3
"""verification/spectral.py against dense matrices built independently: the textbook element
stiffness B^T D B (Voigt) assembled, plus for nodal_pressure the volumetric part
K Bdiv^T A^T S^T diag(V) S A Bdiv written as explicit matrices; the power iteration's largest
eigenvalue against numpy's dense eigvalsh; symmetry of the operator. Exits non-zero on a miss."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import spectral  # noqa: E402

failures = []


def check(name, got, want, rtol):
    ok = abs(got - want) <= rtol * abs(want)
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {got:.12g} against {want:.12g} (rtol {rtol:g})")
    if not ok:
        failures.append(name)


def block_mesh(nx, ny, nz, jitter, seed):
    """A box of nx*ny*nz cubes, each split into six tets around its main diagonal, with the
    interior nodes moved by up to `jitter` of a cell (no element inverts for jitter < 0.2)."""
    rng = np.random.default_rng(seed)
    idx = {}
    X = []
    for k in range(nz + 1):
        for j in range(ny + 1):
            for i in range(nx + 1):
                idx[i, j, k] = len(X)
                p = np.array([i, j, k], float)
                if 0 < i < nx and 0 < j < ny and 0 < k < nz:
                    p += jitter * rng.uniform(-1, 1, 3)
                X.append(p)
    T = []
    paths = ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0))
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                for path in paths:
                    c = [0, 0, 0]
                    tet = [idx[i, j, k]]
                    for axis in path:
                        c[axis] += 1
                        tet.append(idx[i + c[0], j + c[1], k + c[2]])
                    T.append(tet)
    return np.array(X), np.array(T)


def dense_stiffness(X, T, K, G, formulation):
    n, m = len(X), len(T)
    g, V, _ = spectral.tet_geometry(X, T)
    lam = K - 2.0 * G / 3.0
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[np.arange(3), np.arange(3)] += 2.0 * G
    D[3:, 3:] = G * np.eye(3)  # engineering shear strains
    if formulation == "nodal_pressure":
        D = D - K * np.outer([1, 1, 1, 0, 0, 0], [1, 1, 1, 0, 0, 0])  # deviatoric only
    Kd = np.zeros((3 * n, 3 * n))
    Bdiv = np.zeros((m, 3 * n))
    for e in range(m):
        B = np.zeros((6, 12))
        for a in range(4):
            gx, gy, gz = g[e, a]
            B[:, 3 * a:3 * a + 3] = [[gx, 0, 0], [0, gy, 0], [0, 0, gz],
                                     [gy, gx, 0], [0, gz, gy], [gz, 0, gx]]
        dofs = np.ravel([[3 * T[e, a] + c for c in range(3)] for a in range(4)])
        Kd[np.ix_(dofs, dofs)] += V[e] * B.T @ D @ B
        for a in range(4):
            Bdiv[e, 3 * T[e, a]:3 * T[e, a] + 3] += g[e, a]
    if formulation == "nodal_pressure":
        A = np.zeros((n, m))  # thetabar = A theta (volume-weighted nodal average)
        S = np.zeros((m, n))  # thetatilde = S thetabar (mean over the corners)
        for e in range(m):
            for a in T[e]:
                A[a, e] += V[e]
                S[e, a] += 0.25
        A /= A.sum(axis=1, keepdims=True)
        L = S @ A @ Bdiv
        Kd += K * L.T @ np.diag(V) @ L
    Wn = np.zeros(n)
    np.add.at(Wn, T.ravel(), np.repeat(V, 4))
    return Kd, np.repeat(0.25 * Wn, 3)


K, G, rho = 1.6e11, 7.7e10, 7850.0
meshes = {"regular tet": (np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float),
                          np.array([[0, 1, 2, 3]])),
          "3x2x2 jittered block": block_mesh(3, 2, 2, 0.15, 7)}
rng = np.random.default_rng(3)
for name, (X, T) in meshes.items():
    for form in ("constant_strain", "nodal_pressure"):
        apply, vol, _ = spectral.stiffness_operator(X, T, K, G, form)
        Kd, m = dense_stiffness(X, T, K, G, form)
        u = rng.standard_normal(X.shape)
        v = rng.standard_normal(X.shape)
        err = np.linalg.norm(apply(u).ravel() - Kd @ u.ravel()) / np.linalg.norm(Kd @ u.ravel())
        ok = err < 1e-12
        print(f"{'ok  ' if ok else 'FAIL'} {name}, {form}: |K u - K_dense u| / |K_dense u| = "
              f"{err:.2e} (< 1e-12)")
        if not ok:
            failures.append(f"{name} {form} operator")
        sym = abs((v * apply(u)).sum() - (u * apply(v)).sum()) / abs((v * apply(u)).sum())
        ok = sym < 1e-12
        print(f"{'ok  ' if ok else 'FAIL'} {name}, {form}: symmetry v.Ku - u.Kv, relative "
              f"{sym:.2e} (< 1e-12)")
        if not ok:
            failures.append(f"{name} {form} symmetry")
        msq = 1.0 / np.sqrt(rho * m)
        lam_dense = float(np.linalg.eigvalsh(msq[:, None] * Kd * msq[None, :]).max())
        lam, its = spectral.largest_eigenvalue(apply, rho * vol)
        # 1e-6 in lambda is 5e-7 in C*; the iteration stops when lambda changes by < 1e-10.
        check(f"{name}, {form}: power-iteration lambda_max ({its} iterations)", lam, lam_dense,
              1e-6)
# On one element the nodal average is the element's own volume: both formulations coincide, and
# the regular tet's C* is below 1 (0.64): a free single element is the worst case.
X, T = meshes["regular tet"]
c1 = spectral.critical_courant(X, T, rho, K, G, "constant_strain")[0]
c2 = spectral.critical_courant(X, T, rho, K, G, "nodal_pressure")[0]
check("regular tet: C* nodal_pressure = C* constant_strain", c2, c1, 1e-9)
if failures:
    sys.exit(f"test_spectral: {len(failures)} failed: {failures}")
print("test_spectral: ok")
