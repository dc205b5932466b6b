"""1D shock: symmetric plate impact in uniaxial strain against the exact impedance match of
eos-lab (same Steinberg Mie-Grueneisen constants), and the elastic precursor of a perfectly
plastic plate against the Hugoniot elastic limit. See README.md."""
import math
from pathlib import Path

import numpy as np
import yaml

import r3dverif

HERE = Path(__file__).resolve().parent
LENGTH = 0.010  # m, flyer and target thickness
FRACTION = 0.6  # the target shock has crossed this fraction of the target at the compared time
WINDOW = (0.15, 0.75)  # plateau window in units of the exact shock position X_s = Us t

PENALTY = 10.0  # contact stiffness factor of the asymmetric pairs (solver contact: penalty)
DAMPING = 0.1  # the pairs' normal damping, a fraction of critical (contact: damping; README.md)

# The elastic precursor (HEL) runs: one 20 mm target plate on the mirror plane x = 0, compared
# when the precursor has crossed HEL_FRACTION of it, in the window HEL_WINDOW of the similarity
# coordinate xi = X / (c_L t) (the plastic wave is at xi = U_p / c_L = 0.82 for Al 6061, the
# precursor's front at xi = 1; the window is the precursor's plateau between them).
HEL_LENGTH = 0.020  # m
HEL_FRACTION = 0.9
HEL_WINDOW = (0.90, 0.94)

RUNS = {
    "quick": [{"material": "Cu", "velocity": 1000.0, "cells": n} for n in (50, 100, 200, 400)]
    + [{"material": "Cu", "target": "Al6061", "velocity": 1000.0, "cells": n}
       for n in (50, 100, 200, 400)],
    "full": [{"material": m, "velocity": v, "cells": n}
             for m, v in (("Cu", 1000.0), ("Cu", 200.0), ("Cu", 2000.0), ("Al6061", 1000.0))
             for n in (50, 100, 200, 400, 800, 1600)]
    + [{"material": m, "target": t, "velocity": 1000.0, "cells": n}
       for m, t in (("Cu", "Al6061"), ("Al6061", "Cu"))
       for n in (50, 100, 200, 400, 800, 1600)],
}
# Elastic precursor of a perfectly plastic Al 6061 plate at 200 m/s, four resolutions in the
# quick tier (2 s of CPU together), five and Cu at 200 m/s as well in the full tier.
RUNS["quick"] += [{"material": "Al6061", "velocity": 200.0, "cells": n, "hel": True}
                  for n in (100, 200, 400, 800)]
RUNS["full"] += [{"material": m, "velocity": 200.0, "cells": n, "hel": True}
                 for m in ("Al6061", "Cu") for n in (100, 200, 400, 800, 1600)]
# The release: the same symmetric impact later, at RELEASE_TIME * LENGTH / Us, when the shock
# has reflected from the target's free back face and the release fan has run half way back;
# the whole profile against the 1D plate of r3d-axisym (verification/axisym) at REF_FACTOR times
# the cells (at least REF_MIN), Courant REF_COURANT, at the 3D run's own final time.
RELEASE_TIME = 1.5
# The precursor with the Steinberg EOS (perfectly plastic) against the 1D plate. Not with
# Johnson-Cook: its rate term makes the precursor follow the numerical rise time (README.md).
RUNS["quick"] += [{"material": "Al6061", "velocity": 200.0, "cells": n, "hel": True,
                   "strength": "perfectly_plastic"} for n in (100, 200, 400, 800)]
# Cu from 200 cells: at 100 its precursor's window holds 3-4 elements with the plastic wave's
# smear reaching in (+11 % against the plate, full tier of a9f11a4).
RUNS["full"] += [{"material": m, "velocity": 200.0, "cells": n, "hel": True,
                  "strength": "perfectly_plastic"}
                 for m, ns in (("Al6061", (100, 200, 400, 800, 1600)),
                               ("Cu", (200, 400, 800, 1600))) for n in ns]
REF_FACTOR, REF_MIN, REF_COURANT = 10, 2000, 0.2
RUNS["quick"] += [{"material": "Cu", "velocity": 1000.0, "cells": n, "release": True}
                  for n in (50, 100, 200, 400)]
RUNS["full"] += [{"material": m, "velocity": 1000.0, "cells": n, "release": True}
                 for m in ("Cu", "Al6061") for n in (50, 100, 200, 400, 800, 1600)]


def target_of(p):
    return p.get("target", p["material"])


def run_name(p):
    if p.get("release"):
        return f"{p['material']}_{p['velocity']:g}ms_release_N{p['cells']}"
    if p.get("hel") and "strength" in p:
        return f"{p['material']}_{p['velocity']:g}ms_HEL_MG_N{p['cells']}"
    if p.get("hel"):
        return f"{p['material']}_{p['velocity']:g}ms_HEL_N{p['cells']}"
    if target_of(p) != p["material"]:
        return f"{p['material']}_on_{target_of(p)}_{p['velocity']:g}ms_N{p['cells']}"
    return f"{p['material']}_{p['velocity']:g}ms_N{p['cells']}"


def series_name(p):
    if p.get("release"):
        return f"{p['material']} {p['velocity']:g} m/s release"
    if p.get("hel") and "strength" in p:
        return f"{p['material']} {p['velocity']:g} m/s Mie-Grueneisen perfectly plastic (HEL, 1D plate)"
    if p.get("hel"):
        return f"{p['material']} {p['velocity']:g} m/s perfectly plastic (HEL)"
    if target_of(p) != p["material"]:
        return f"{p['material']} on {target_of(p)} {p['velocity']:g} m/s"
    return f"{p['material']} {p['velocity']:g} m/s"


def hel_reference(material):
    """The elastic precursor of a perfectly plastic solid with the logarithmic linear EOS
    P = K ln(rho/rho0) (K = the file's Ks) and the hypoelastic deviator s_xx = -4G/3 ln(rho/rho0)
    in uniaxial strain: it yields at ln(rho/rho0) = Y0/(2G), where -sigma_xx is the Hugoniot
    elastic limit HEL = (K + 4G/3) Y0/(2G) (exact at finite strain). The precursor's particle
    velocity from the jump conditions (Lagrangian, from rest): u = sqrt(HEL (1 - rho0/rho)/rho0).
    """
    with open(r3dverif.ROOT / "eos_lab/materials" / f"{material}.yaml") as f:
        m = yaml.safe_load(f)
    rho0 = m["ambient"]["rho0"]["value"]
    K = m["ambient"]["Ks"]["value"]
    G = m["strength"]["G0"]["value"]
    Y0 = m["strength"]["Y0"]["value"]
    strain = Y0 / (2.0 * G)
    hel = (K + 4.0 * G / 3.0) * strain
    u = math.sqrt(hel * (1.0 - math.exp(-strain)) / rho0)
    return {"rho0": rho0, "K": K, "G": G, "Y0": Y0, "HEL": hel, "u": u,
            "cL": math.sqrt((K + 4.0 * G / 3.0) / rho0)}


def run_hel(ctx, p):
    """The precursor window 0.90 < xi < 0.94 of xi = X / (c_L t), c_L of the linear-EOS
    reference. With the linear EOS (no "strength" key) against the exact HEL; with the Steinberg
    EOS (p["strength"]) against the 1D plate at REF_FACTOR times the cells, in the same window
    (it lies inside either precursor's plateau)."""
    V = p["velocity"]
    ref = hel_reference(p["material"])
    plate = "strength" in p
    t = HEL_FRACTION * HEL_LENGTH / ref["cL"]
    h = HEL_LENGTH / p["cells"]
    scene = ctx.write_scene(HERE / "scene_hel.yaml.in", material=p["material"],
                            velocity=f"{V:g}", half_velocity=f"{V / 2:.17g}",
                            length=f"{HEL_LENGTH:g}", width=f"{h:.17g}", cells=p["cells"],
                            end_time=f"{t:.17g}", eos="mie_gruneisen" if plate else "linear",
                            strength=p.get("strength", "perfectly_plastic"))
    out, cpu, wall, fom = ctx.solve(scene)
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    X = frames[0]["position"][:, 0]
    Xe = X[mesh["connectivity"]].mean(axis=1)
    last = frames[-1]
    t = last["time"]
    # In uniaxial compression s_yy = s_zz = -s_xx/2 and s_xx < 0, so the von Mises stress is
    # -3/2 s_xx and -sigma_xx = P - s_xx = P + 2/3 sigma_vm (without q, which is 0 in a plateau).
    sx = last["pressure"] + 2.0 / 3.0 * last["von_mises"]
    u = last["velocity"][:, 0] + V / 2  # lab frame: the target at rest ahead of the waves

    def win(x):
        xi = x / (ref["cL"] * t)
        return (xi > HEL_WINDOW[0]) & (xi < HEL_WINDOW[1])

    we, wn = win(Xe), win(X)
    if not we.any() or not wn.any():
        raise r3dverif.RunError("no element in the precursor window")
    res = {"h": h, "cpu_s": cpu, "wall_s": wall, "tets": int(fom.get("tets", 0)),
           "cycles": fom.get("cycles")}
    sigma_ref, up_ref = ref["HEL"], ref["u"]
    if plate:
        cells = max(REF_MIN, REF_FACTOR * p["cells"])
        Xr, ur, Xc, _, sr, cpu_ref = plate_reference(ctx, p["material"], V, cells, t,
                                                     strength=p["strength"], length=HEL_LENGTH)
        if not win(Xc).any() or not win(Xr).any():
            raise r3dverif.RunError("no cell of the 1D plate in the precursor window")
        sigma_ref, up_ref = float(-sr[win(Xc)].mean()), float(ur[win(Xr)].mean())
        note = f"r3d-axisym plate, {cells} cells, {cpu_ref:.1f} s of CPU"
        res["reference_note"] = {q: note for q in ("precursor_sigma_x", "precursor_up")}
    energy_error = r3dverif.read_energy(out / "energy.jsonl")[-1]["total_error_rel"]
    res["quantities"] = {"precursor_sigma_x": (float(sx[we].mean()), sigma_ref),
                         "precursor_up": (float(u[wn].mean()), up_ref),
                         "energy_error": (energy_error, 0.0)}
    return res


def plate_material(material, strength="none"):
    """The `material:` block of an r3d-axisym plate with the constants of
    eos_lab/materials/<material>.yaml: the Steinberg EOS, no strength or perfectly plastic (G0,
    Y0)."""
    with open(r3dverif.ROOT / "eos_lab/materials" / f"{material}.yaml") as f:
        mat = yaml.safe_load(f)
    v = lambda block, key: block[key]["value"]
    mg = {k: v(mat["mie_gruneisen"], k) for k in ("C0", "S1", "S2", "S3", "gamma0", "b")}
    if mg["S2"] != 0 or mg["S3"] != 0:
        raise r3dverif.RunError(f"{material}: the 1D plate has no S2, S3 terms")
    text = (f"material:\n  rho0: {v(mat['ambient'], 'rho0'):.17g}\n"
            f"  eos: {{type: mie_gruneisen, C0: {mg['C0']:.17g}, S1: {mg['S1']:.17g}, "
            f"gamma0: {mg['gamma0']:.17g}, b: {mg['b']:.17g}}}\n")
    st = mat["strength"]
    if strength == "perfectly_plastic":
        text += f"  strength: {{G: {v(st, 'G0'):.17g}, A: {v(st, 'Y0'):.17g}}}\n"
    elif strength != "none":
        raise r3dverif.RunError(f"plate_material: strength {strength!r} is not used here")
    return text


def plate_reference(ctx, material, velocity, cells, end_time, strength="none", length=LENGTH):
    """The 1D plate of r3d-axisym for this symmetric impact (the file's constants): (node X0,
    node lab-frame velocity, cell X0, cell pressure, cell axial stress, CPU s) at end_time."""
    text = (f"plate: {{L0: {length:.17g}, velocity: {velocity / 2:.17g}, cells: {cells}}}\n"
            f"end_time: {end_time:.17g}\ncourant: {REF_COURANT}\n"
            + plate_material(material, strength=strength))
    scene = ctx.run_dir / "plate_reference.yaml"
    scene.write_text(text)
    nodes, cells_csv = ctx.run_dir / "reference_nodes.csv", ctx.run_dir / "reference_cells.csv"
    _, cpu, _ = ctx.call(["r3d-axisym", scene, "--threads", 1, "--nodes", nodes,
                          "--cells", cells_csv])
    n = np.loadtxt(nodes, delimiter=",", skiprows=1)
    c = np.loadtxt(cells_csv, delimiter=",", skiprows=1)
    X0 = np.linspace(0.0, length, len(n))
    return X0, n[:, 5] + velocity / 2, c[:, 1], c[:, 3], c[:, 4], cpu


def symmetric_scene(ctx, p, end_time):
    """scene.yaml.in for the symmetric impact p (strength off) ending at end_time."""
    V, h = p["velocity"], LENGTH / p["cells"]
    return ctx.write_scene(HERE / "scene.yaml.in", material=p["material"], velocity=f"{V:g}",
                           half_velocity=f"{V / 2:.17g}", length=f"{LENGTH:g}",
                           width=f"{h:.17g}", cells=p["cells"], end_time=f"{end_time:.17g}",
                           strength="none")


def run_release(ctx, p):
    V = p["velocity"]
    Us = ctx.impact(p["material"], p["material"], V)["target"]["Us"]
    h = LENGTH / p["cells"]
    out, cpu, wall, fom = ctx.solve(symmetric_scene(ctx, p, RELEASE_TIME * LENGTH / Us))
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    X = frames[0]["position"][:, 0]
    last = frames[-1]
    u = last["velocity"][:, 0] + V / 2  # lab frame
    Xe = X[mesh["connectivity"]].mean(axis=1)
    Pe = last["pressure"]
    # cpu_s is the 3D run's own cost; the reference's is in the record's note.
    ref_cells = max(REF_MIN, REF_FACTOR * p["cells"])
    Xr, ur, Xc, Pr, _, cpu_ref = plate_reference(ctx, p["material"], V, ref_cells, last["time"])
    tgt, te = X > 0.0, Xe > 0.0
    u_ref = np.interp(X[tgt], Xr, ur)
    P_ref = np.interp(Xe[te], Xc, Pr)
    # L1 norms over the target relative to the reference profile's own L1 norm.
    L1_up = float(np.abs(u[tgt] - u_ref).mean() / np.abs(u_ref).mean())
    L1_P = float(np.abs(Pe[te] - P_ref).mean() / np.abs(P_ref).mean())
    back = X >= LENGTH * (1.0 - 1e-9)
    energy_error = r3dverif.read_energy(out / "energy.jsonl")[-1]["total_error_rel"]
    return {"quantities": {"L1_up_release": (L1_up, 0.0), "L1_P_release": (L1_P, 0.0),
                           "free_surface_velocity": (float(u[back].mean()), float(ur[-1])),
                           "energy_error": (energy_error, 0.0)},
            "h": h, "cpu_s": cpu, "wall_s": wall, "tets": int(fom.get("tets", 0)),
            "cycles": fom.get("cycles"),
            "reference_note": {q: f"r3d-axisym plate, {ref_cells} cells, {cpu_ref:.1f} s of CPU"
                               for q in ("L1_up_release", "L1_P_release",
                                         "free_surface_velocity")}}


def run(ctx, p):
    if p.get("release"):
        return run_release(ctx, p)
    if p.get("hel"):
        return run_hel(ctx, p)
    V = p["velocity"]
    asym = target_of(p) != p["material"]
    exact = ctx.impact(p["material"], target_of(p), V)["target"]
    up, P, Us = exact["up"], exact["P"], exact["Us"]
    t = FRACTION * LENGTH / Us
    h = LENGTH / p["cells"]
    if asym:  # lab frame, two bodies meeting through the surface contact
        scene = ctx.write_scene(HERE / "scene_asym.yaml.in", material=p["material"],
                                target=target_of(p), velocity=f"{V:g}", length=f"{LENGTH:g}",
                                width=f"{h:.17g}", cells=p["cells"], end_time=f"{t:.17g}",
                                strength="none", penalty=f"{PENALTY:g}",
                                damping=f"{DAMPING:g}")
    else:
        scene = symmetric_scene(ctx, p, t)
    out, cpu, wall, fom = ctx.solve(scene)
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    X = frames[0]["position"][:, 0]  # Lagrangian coordinate (initial x), m
    last = frames[-1]
    t = last["time"]  # the run ends on the first cycle at or past end_time
    # Lab frame: the target is at rest before the shock (the symmetric runs are made in the
    # centre-of-mass frame).
    u = last["velocity"][:, 0] + (0.0 if asym else V / 2)
    conn = mesh["connectivity"]
    Xe = X[conn].mean(axis=1)  # element centroids, initial
    Pe = last["pressure"]
    Xs = Us * t  # exact shock position in the target, Lagrangian

    tgt = X > 0.0
    win = (X > WINDOW[0] * Xs) & (X < WINDOW[1] * Xs)
    wine = (Xe > WINDOW[0] * Xs) & (Xe < WINDOW[1] * Xs)
    up_plateau = float(u[win].mean())
    P_plateau = float(Pe[wine].mean())

    # L1 norms over the whole target, relative to the exact profile's integral over [0, X_s].
    u_exact = np.where(X < Xs, up, 0.0)
    L1_up = float(np.abs(u - u_exact)[tgt].mean() * LENGTH / (up * Xs))
    te = Xe > 0.0
    P_exact = np.where(Xe < Xs, P, 0.0)
    L1_P = float(np.abs(Pe - P_exact)[te].mean() * LENGTH / (P * Xs))

    # Shock position: where the nodal velocity profile falls through up/2 (linear interpolation
    # between the planes of nodes), the last such crossing from the interface outwards.
    planes = np.unique(np.round(X[tgt] / h).astype(int))
    xs = np.array([k * h for k in planes])
    us = np.array([u[tgt][np.round(X[tgt] / h).astype(int) == k].mean() for k in planes])
    above = np.nonzero(us >= up / 2)[0]
    k = above[-1]
    if k + 1 >= len(xs):
        raise r3dverif.RunError("the shock has left the target")
    x_cross = xs[k] + (us[k] - up / 2) / (us[k] - us[k + 1]) * (xs[k + 1] - xs[k])
    Us_measured = float(x_cross / t)

    # The run's own energy balance (energy.jsonl): the plateau's internal energy deficit is
    # this error (see README.md).
    energy_error = r3dverif.read_energy(out / "energy.jsonl")[-1]["total_error_rel"]

    return {"quantities": {"plateau_P": (P_plateau, P), "plateau_up": (up_plateau, up),
                           "shock_speed": (Us_measured, Us), "L1_up": (L1_up, 0.0),
                           "L1_P": (L1_P, 0.0), "energy_error": (energy_error, 0.0)},
            "h": h, "cpu_s": cpu, "wall_s": wall, "tets": int(fom.get("tets", 0)),
            "cycles": fom.get("cycles")}
