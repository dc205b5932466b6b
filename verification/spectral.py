"""The explicit cycle's stability limit from the mesh itself: the largest eigenfrequency of the
linearised, undamped system (lumped mass, linear elastic tetrahedra as the solver builds them) by
power iteration, and the Courant number at which the central-difference step reaches 2/omega_max
for the solver's time-step estimate h_min/c_L (h_min the element's smallest altitude).

    C* = (2 / omega_max) / min_e (h_e / c_L)

Both element formulations of solver/README.md are linearised exactly:
- constant_strain: one volumetric strain per element, P_e = -K theta_e;
- nodal_pressure: the EOS sees the mean over the element's corners of the nodal volume ratios
  J_a = sum_f V_f / sum_f V0_f, so the volumetric energy is 1/2 K sum_e V0_e thetatilde_e^2 with
  thetatilde_e = mean_{a in e} thetabar_a, thetabar_a = sum_{f ni a} V0_f theta_f / sum_f V0_f;
  the stiffness is its exact second derivative (applied by the adjoint of the two averages).
The deviatoric part is 2G dev(eps) per element for both. Artificial viscosity is left out (it
lowers the limit a little in compressed elements); used by the stability case (README there).
"""
import numpy as np


def tet_geometry(X, T):
    """Shape-function gradients (m, 4, 3), volumes (m,) and smallest altitudes 3V/A_max (m,)."""
    x0 = X[T[:, 0]]
    J = np.stack([X[T[:, 1]] - x0, X[T[:, 2]] - x0, X[T[:, 3]] - x0], axis=2)
    Jinv = np.linalg.inv(J)  # its rows are the gradients of N1..N3
    g = np.empty((len(T), 4, 3))
    g[:, 1:, :] = Jinv
    g[:, 0, :] = -Jinv.sum(axis=1)
    V = np.abs(np.linalg.det(J)) / 6.0
    faces = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))
    area = np.stack([0.5 * np.linalg.norm(np.cross(X[T[:, b]] - X[T[:, a]],
                                                   X[T[:, c]] - X[T[:, a]]), axis=1)
                     for a, b, c in faces], axis=1)
    return g, V, 3.0 * V / area.max(axis=1)


def stiffness_operator(X, T, K, G, formulation):
    """u (n, 3) -> K u (n, 3), the linearised internal force, and the nodal volumes sum_e V_e/4
    (n,) and altitudes (m,)."""
    if formulation not in ("constant_strain", "nodal_pressure"):
        raise ValueError(f"unknown formulation '{formulation}'")
    g, V, h = tet_geometry(X, T)
    n = len(X)
    flat = T.ravel()
    W = np.zeros(n)
    np.add.at(W, flat, np.repeat(V, 4))  # sum of the adjacent element volumes per node

    def apply(u):
        grad = np.einsum("mai,maj->mij", u[T], g)
        eps = 0.5 * (grad + grad.transpose(0, 2, 1))
        theta = np.trace(eps, axis1=1, axis2=2)
        sig = 2.0 * G * (eps - theta[:, None, None] / 3.0 * np.eye(3))
        if formulation == "nodal_pressure":
            bar = np.zeros(n)
            np.add.at(bar, flat, np.repeat(V * theta, 4))
            bar /= W
            r = K * V * bar[T].mean(axis=1)  # d(energy)/d(thetatilde_e)
            s = np.zeros(n)
            np.add.at(s, flat, np.repeat(0.25 * r, 4))  # ... / d(thetabar_a)
            p = (s[T] / W[T]).sum(axis=1)  # ... / d(theta_f), per unit volume of f
        else:
            p = K * theta
        sig = sig + p[:, None, None] * np.eye(3)
        f = np.zeros((n, 3))
        np.add.at(f, T, np.einsum("mij,maj->mai", sig, g) * V[:, None, None])
        return f

    return apply, 0.25 * W, h


def largest_eigenvalue(apply, m, iterations=5000, rtol=1e-10, seed=1):
    """lambda_max of M^-1 K (M = diag(m) per component) by power iteration with the Rayleigh
    quotient in the M inner product; returns (lambda, iterations used)."""
    rng = np.random.default_rng(seed)
    u = rng.standard_normal((len(m), 3))
    lam_old = 0.0
    for k in range(1, iterations + 1):
        f = apply(u)
        lam = float((u * f).sum() / (m[:, None] * u * u).sum())
        u = f / m[:, None]
        u /= np.sqrt((m[:, None] * u * u).sum())
        if k > 20 and abs(lam - lam_old) <= rtol * lam:
            return lam, k
        lam_old = lam
    return lam, iterations


def critical_courant(X, T, rho, K, G, formulation):
    """C* = (2/omega_max) / min_e(h_e/c_L) for an isotropic linear elastic body (c_L^2 =
    (K + 4G/3)/rho): the Courant number at which the solver's undamped step reaches the
    central-difference limit. Returns (C*, omega_max, min h/c_L, iterations)."""
    apply, vol, h = stiffness_operator(np.asarray(X, float), np.asarray(T, int), K, G,
                                       formulation)
    lam, its = largest_eigenvalue(apply, rho * vol)
    cL = np.sqrt((K + 4.0 * G / 3.0) / rho)
    dt_est = float((h / cL).min())
    omega = float(np.sqrt(lam))
    return (2.0 / omega) / dt_est, omega, dt_est, its
