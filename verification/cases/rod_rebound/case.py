"""Rod rebound on a rigid wall: an elastic rod end-on (1D bar theory: contact time 2L/c0,
stress rho c0 v, restitution 1), a stubby elastic cylinder tilted 10, 30, 60 degrees on a
frictionless and a Coulomb wall (against the rigid-body impact of the same cylinder, Routh's
impulse integration with restitution 1), and an elastic-plastic rod (mushrooming, reduced
restitution) as a convergence study. See README.md."""
import math
from pathlib import Path

import numpy as np

import r3dverif

HERE = Path(__file__).resolve().parent
GAP = 1.0e-6  # m between the lowest point and the wall at t = 0
# Steel-like, isotropic elastic: E = 200 GPa, nu = 0.3.
RHO0, E, NU = 7850.0, 2.0e11, 0.3
K = E / (3.0 * (1.0 - 2.0 * NU))
G = E / (2.0 * (1.0 + NU))
C0 = math.sqrt(E / RHO0)  # bar speed, m/s
Y0 = 1.0e9  # Pa, yield stress of the elastic-plastic rod
# The slender rod (end-on) and the stubby cylinder (tilted).
ROD = {"L": 0.050, "R": 0.0025}
CYL = {"L": 0.020, "R": 0.005}

RES = (4000, 12000, 36000)
TILTS = (10.0, 30.0, 60.0)
RUNS = {
    "quick": [{"kind": "axial", "tets": 4000},
              {"kind": "tilted", "tilt": 30.0, "mu": 0.0, "tets": 4000},
              {"kind": "tilted", "tilt": 30.0, "mu": 0.3, "tets": 4000},
              {"kind": "plastic", "tets": 4000}],
    "full": [{"kind": "axial", "tets": n} for n in RES]
    + [{"kind": "tilted", "tilt": t, "mu": mu, "tets": n}
       for t in TILTS for mu in (0.0, 0.3) for n in RES]
    + [{"kind": "plastic", "tets": n} for n in RES],
}


def run_name(p):
    k = p["tets"] // 1000
    if p["kind"] == "tilted":
        return f"tilt{p['tilt']:g}_mu{p['mu']:g}_{k}k"
    return f"{p['kind']}_{k}k"


def series_name(p):
    if p["kind"] == "tilted":
        fr = "frictionless" if p["mu"] == 0 else f"mu {p['mu']:g}"
        return f"tilt {p['tilt']:g} deg, {fr}"
    return {"axial": "elastic end-on", "plastic": "elastic-plastic end-on"}[p["kind"]]


def rigid_rebound(L, R, tilt_deg, mu, v0, e=1.0, steps=200000):
    """Rigid cylinder (axis in the x-z plane, tilted from z) falling at v0 without spin onto the
    wall z = 0 at its lowest rim point: Routh's integration over the normal impulse with Coulomb
    friction mu (stick when the impulse ratio needed is within mu), compression ends at zero
    normal contact velocity, restitution e (Poisson: total normal impulse (1 + e) times that of
    compression). Returns (vx, vz, wy) after impact per unit mass-free quantities."""
    th = math.radians(tilt_deg)
    m = math.pi * R * R * L  # per unit density: velocities do not depend on it
    inertia = m * (3.0 * R * R + L * L) / 12.0  # about y through the centre of mass
    rx = -0.5 * L * math.sin(th) + R * math.cos(th)
    rz = -0.5 * L * math.cos(th) - R * math.sin(th)
    vx, vz, wy = 0.0, -v0, 0.0

    def contact(vx, vz, wy):  # velocity of the contact point: v + w x r, w = (0, wy, 0)
        return vx + wy * rz, vz - wy * rx

    # Impulse needed per unit normal impulse to keep sticking (du_t = 0).
    stick_ratio = (rz * rx / inertia) / (1.0 / m + rz * rz / inertia)
    ut, un = contact(vx, vz, wy)
    # Normal impulse of compression, from a first pass; then the whole impact.
    pn_total = None
    dpn = 4.0 * m * v0 / steps
    pn, pn_comp = 0.0, None
    while True:
        ut, un = contact(vx, vz, wy)
        if pn_comp is None and un >= 0.0:
            pn_comp = pn
            pn_total = (1.0 + e) * pn_comp
        if pn_total is not None and pn >= pn_total:
            break
        if abs(ut) < 1e-9 * v0 and abs(stick_ratio) <= mu:
            dpt = stick_ratio * dpn
        elif abs(ut) < 1e-9 * v0:
            # Cannot stick: slides opposite to the slip the normal impulse would start.
            slip = -rz * rx / inertia  # du_t per unit dpn without friction
            dpt = -mu * math.copysign(1.0, slip) * dpn
        else:
            dpt = -mu * math.copysign(1.0, ut) * dpn
            # Do not reverse the slip within a step: stop at sticking.
            A, B = 1.0 / m + rz * rz / inertia, rz * rx / inertia
            if ut * (ut + dpt * A - dpn * B) < 0.0:
                dpt = (dpn * B - ut) / A  # lands on u_t = 0 (then sticks or slides on)
        vx += dpt / m
        vz += dpn / m
        wy += (rz * dpt - rx * dpn) / inertia
        pn += dpn
    return vx, vz, wy


def lumped_masses(x0, conn, rho0):
    a = x0[conn[:, 1]] - x0[conn[:, 0]]
    b = x0[conn[:, 2]] - x0[conn[:, 0]]
    c = x0[conn[:, 3]] - x0[conn[:, 0]]
    vol = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    m = np.zeros(len(x0))
    for k in range(4):
        np.add.at(m, conn[:, k], rho0 * vol / 4.0)
    return m, vol


def rigid_motion(m, x, v):
    """Momentum, centre-of-mass velocity and angular velocity (I^-1 L about the centre) of a
    set of nodes."""
    M = m.sum()
    xc = (m[:, None] * x).sum(axis=0) / M
    P = (m[:, None] * v).sum(axis=0)
    r = x - xc
    Lmom = (m[:, None] * np.cross(r, v)).sum(axis=0)
    inertia = (m * (r * r).sum(axis=1)).sum() * np.eye(3) - np.einsum("i,ij,ik->jk", m, r, r)
    return P, P / M, np.linalg.solve(inertia, Lmom)


def contact_window(energy):
    """First and last instants at which the wall acted (its booked work changed), s."""
    t = np.array([e["t"] for e in energy])
    w = np.array([e["wall_work"] for e in energy])
    active = np.nonzero(np.diff(w) != 0.0)[0]
    if len(active) == 0:
        raise r3dverif.RunError("the rod never touched the wall")
    return float(t[active[0]]), float(t[active[-1] + 1])


def run(ctx, p):
    kind = p["kind"]
    geo = CYL if kind == "tilted" else ROD
    L, R = geo["L"], geo["R"]
    tilt = p.get("tilt", 0.0)
    th = math.radians(tilt)
    axis = np.array([math.sin(th), 0.0, math.cos(th)])
    zc = 0.5 * L * math.cos(th) + R * math.sin(th) + GAP
    centre = np.array([0.0, 0.0, zc])
    a, b = centre - 0.5 * L * axis, centre + 0.5 * L * axis

    def vec(u):
        return "[" + ", ".join(f"{c:.17g}" for c in u) + "]"

    shape = ctx.write_scene(HERE / "shape.yaml.in", name="shape.yaml", a=vec(a), b=vec(b),
                            radius=f"{R:.17g}", gap=f"{GAP:g}", target_tets=p["tets"])
    _, cpu_mesh, wall_mesh = ctx.call(["reactor3d", "mesh", shape, "-o", ctx.run_dir / "rod.msh"])
    return measure(ctx, p, "rod.msh", cpu_mesh, wall_mesh)


def measure(ctx, p, mesh_file, cpu_mesh=0.0, wall_mesh=0.0, courant=0.6,
            viscosity="{linear: 0.06, quadratic: 1.5}", allow_blowup=False,
            formulation="nodal_pressure"):
    """Runs the rod of p on RUN_DIR/mesh_file and measures it. With allow_blowup, a run that
    stops with the solver's blow-up message returns {"blew_up": message, ...} instead of
    raising (the stability case's Courant sweep, which also runs the plain tet)."""
    kind = p["kind"]
    L = (CYL if kind == "tilted" else ROD)["L"]
    R = (CYL if kind == "tilted" else ROD)["R"]
    tilt = p.get("tilt", 0.0)
    v0 = 50.0 if kind == "plastic" else 10.0
    tc = 2.0 * L / C0
    if kind == "tilted":
        end = 60e-6
        times = [end]
    else:
        end = 1.3 * tc if kind == "axial" else 2.0 * tc
        times = [0.75 * L / C0, end]
    strength = (f"{{type: perfectly_plastic, G: {G:.17g}, Y0: {Y0:g}}}" if kind == "plastic"
                else f"{{type: elastic, G: {G:.17g}}}")
    scene = ctx.write_scene(HERE / "scene.yaml.in",
                            what="elastic-plastic" if kind == "plastic" else "elastic",
                            velocity=f"{v0:g}", friction=f"{p.get('mu', 0.0):g}",
                            tilt=f"{tilt:g}", end_time=f"{end:.17g}", courant=f"{courant:g}",
                            viscosity=viscosity,
                            times="[" + ", ".join(f"{t:.17g}" for t in times) + "]",
                            wall_velocity=f"{1e-7 * v0:g}", rho0=f"{RHO0:g}", K=f"{K:.17g}",
                            strength=strength, mesh=mesh_file, formulation=formulation)
    if allow_blowup:
        out = ctx.run_dir / "out"
        rc, stdout, stderr, cpu, wall = ctx.call_status(
            ["reactor3d", "run", scene, "-o", out, "--threads", ctx.threads])
        (ctx.run_dir / "stdout.txt").write_text(stdout)
        (ctx.run_dir / "stderr.txt").write_text(stderr)
        if rc != 0:
            msg = [ln for ln in stderr.splitlines() if "blow-up at t =" in ln]
            return {"blew_up": msg[-1] if msg else None, "rc": rc, "stderr": stderr,
                    "cpu_s": cpu + cpu_mesh, "wall_s": wall + wall_mesh}
        fom = {}
        for line in stdout.splitlines():
            if line.startswith("FOM "):
                fom = {k: float(v) for k, v in (kv.split("=") for kv in line.split()[1:])}
    else:
        out, cpu, wall, fom = ctx.solve(scene)
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    conn = mesh["connectivity"]
    ntet = len(conn)
    x0 = frames[0]["position"]
    m, vol0 = lumped_masses(x0, conn, RHO0)
    h = (6.0 * math.sqrt(2.0) * vol0.sum() / ntet) ** (1.0 / 3.0)
    energy = r3dverif.read_energy(out / "energy.jsonl")
    E0 = energy[0]["kinetic"] + energy[0]["internal"]
    last = energy[-1]
    t_first, t_off = contact_window(energy)
    t_on = float(x0[:, 2].min()) / v0  # the lowest node reaches the wall (free flight before)
    if not t_first <= t_on + 1e-12 or t_on < t_first - 2.0 * energy[1]["dt"]:
        raise r3dverif.RunError(f"first wall action at {t_first:.3g} s, expected {t_on:.3g} s")
    if t_off >= 0.999 * last["t"]:
        raise r3dverif.RunError(f"still in contact at the end ({last['t']:.3g} s)")
    P, vcm, w = rigid_motion(m, frames[-1]["position"], frames[-1]["velocity"])
    Mtot = m.sum()
    xf = frames[-1]["position"]
    r_f = xf - (m[:, None] * xf).sum(axis=0) / Mtot
    inertia_f = ((m * (r_f * r_f).sum(axis=1)).sum() * np.eye(3)
                 - np.einsum("i,ij,ik->jk", m, r_f, r_f))
    # Kinetic energy of the rigid motion (translation + rotation); the rest is vibration.
    ke_rigid = 0.5 * Mtot * float(vcm @ vcm) + 0.5 * float(w @ inertia_f @ w)
    q = {"energy_change": ((last["kinetic"] + last["internal"]) / E0 - 1.0, 0.0),
         "energy_balance": (last["total_error_rel"], 0.0)}
    if kind == "axial":
        mid = frames[1]
        xe = mid["position"][conn].mean(axis=1)
        slab = np.abs(xe[:, 2] - 0.5 * L) < 0.1 * L
        # Uniaxial stress -sigma_zz = sigma: P = sigma/3, von Mises = sigma, so sigma = P + 2/3 vm.
        sig = (mid["pressure"][slab] + 2.0 / 3.0 * mid["von_mises"][slab])
        q.update({"contact_time": (t_off - t_on, tc),
                  "restitution": (float(vcm[2]) / v0, 1.0),
                  "mid_stress": (float((sig * vol0[slab]).sum() / vol0[slab].sum()),
                                 RHO0 * C0 * v0),
                  "rebound_energy_fraction": (ke_rigid / E0, 1.0)})
    elif kind == "tilted":
        vx_r, vz_r, wy_r = rigid_rebound(L, R, tilt, p["mu"], v0)
        if p["mu"] > 0:
            # Coulomb bounds the wall's total tangential impulse by mu times its normal one.
            q["friction_impulse_ratio"] = (abs(float(P[0])) / (p["mu"] * (float(P[2]) + Mtot * v0)),
                                           0.0)
        q.update({"vz_over_v0": (float(vcm[2]) / v0, vz_r / v0),
                  "omega_y": (float(w[1]), wy_r),
                  "vx_over_v0": (float(vcm[0]) / v0, vx_r / v0),
                  "contact_time": (t_off - t_on, float("nan")),
                  "rebound_energy_fraction": (ke_rigid / E0, (vx_r ** 2 + vz_r ** 2 + wy_r ** 2
                                                              * (3 * R * R + L * L) / 12.0)
                                              / v0 ** 2)})
    else:
        face = x0[:, 2] < x0[:, 2].min() + 0.05 * h
        r = np.hypot(xf[:, 0] - xf[:, 0].mean(), xf[:, 1] - xf[:, 1].mean())
        q.update({"restitution": (float(vcm[2]) / v0, float("nan")),
                  "contact_time": (t_off - t_on, float("nan")),
                  "face_radius_ratio": (float(r[face].max()) / R, float("nan")),
                  "length_ratio": (float(xf[:, 2].max() - xf[:, 2].min()) / L, float("nan")),
                  "plastic_work_fraction": (last["plastic_work"] / E0, float("nan"))})
    return {"quantities": q, "h": h, "cpu_s": cpu + cpu_mesh, "wall_s": wall + wall_mesh,
            "tets": ntet, "cycles": fom.get("cycles"), "extra": {"t_on": t_on, "t_off": t_off}}


# The corner contact's duration has no converged value (README.md): reported only.
NOT_EXTRAPOLATED = {"contact_time"}


def finalize(records):
    """Where there is no theory (reference NaN), the reference of a series with three
    resolutions is its Richardson extrapolation (the convergence study), or its finest run when
    the three are not monotone; with fewer it stays unset (the value is reported)."""
    keys = dict.fromkeys((r["series"], r["quantity"]) for r in records
                         if (r["reference"] is None or not math.isfinite(r["reference"]))
                         and r["quantity"] not in NOT_EXTRAPOLATED)
    for s, qn in keys:
        rs = sorted((r for r in records if r["series"] == s and r["quantity"] == qn),
                    key=lambda r: -r["h"])
        if len(rs) != 3:
            continue
        ext = r3dverif.richardson([r["h"] for r in rs], [r["value"] for r in rs])
        for r in rs:
            if ext is not None:
                r["reference"] = ext[0]
                r["reference_note"] = f"Richardson extrapolation (observed order {ext[1]:.2f})"
            else:  # not monotone: the differences to the finest run show the convergence
                r["reference"] = rs[-1]["value"]
                r["reference_note"] = "finest run (the three are not monotone in h)"
