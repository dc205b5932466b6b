"""Stability where methods fail: a Courant-number sweep through the stability limit (and that the
limit is detected), the artificial viscosity off/on behind a shock (post-shock ringing), a poor
external (Gmsh, unoptimised) mesh against the same mesh after `reactor3d mesh improve` (time step
and error), and the plain tetrahedron's volumetric locking in the J2 Taylor bar against the
locking-free element. Each has its chart (stability_*.png). See README.md."""
import hashlib
import importlib.util
import json
import re
import sys
from pathlib import Path

import numpy as np

import r3dverif
import spectral

sys.path.insert(0, str(r3dverif.ROOT / "scripts"))
from plot_mesh_cap import read_msh  # noqa: E402  (the .msh reader the mesh scripts share)

HERE = Path(__file__).resolve().parent
CASES = HERE.parent


def _load(name):
    spec = importlib.util.spec_from_file_location(f"stability_uses_{name}",
                                                  CASES / name / "case.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


ROD = _load("rod_rebound")
TAYLOR = _load("taylor_j2_227")
GMSH = "/usr/bin/gmsh"
LENGTH = 0.010  # m, flyer and target of the shock column
FRACTION = 0.6  # the target shock has crossed this fraction of the target
VISC_ON = "{linear: 0.06, quadratic: 1.5}"
VISC_OFF = "{linear: 0, quadratic: 0}"
COURANT_TETS = 4000  # target of the sweep's mesh (2.6k tets), unless a run names another
# Within this fraction of the mesh's spectral limit C* (spectral.py) a run may go either way (the
# artificial viscosity, left out of C*, shortens the step in compressed elements, which moves the
# observed limit up to 1.015-1.035 C* for the plain tet; the step is re-evaluated as the rod
# deforms); beyond it the outcome must be the predicted one.
SPECTRAL_BAND = 0.02
# Without the viscosity the limit is C* itself: the band of the sweep's viscosity-off runs
# (measured: nodal_pressure stable at C/C* = 1.0043 and blown up at 1.0097; the plain tet stable
# at 0.9852 and blown up at 1.0049).
SPECTRAL_BAND_UNDAMPED = 0.01

RUNS = {
    "quick": [{"kind": "courant", "C": c} for c in (0.6, 1.0, 1.7, 2.0, 3.0)]
    # The viscosity off on either side of C* = 1.852 (outside the 1 % band: asserted).
    + [{"kind": "courant", "C": c, "viscosity": False} for c in (1.83, 1.90)]
    + [{"kind": "viscosity", "on": on, "cells": 200} for on in (True, False)]
    + [{"kind": "mesh", "quality": q, "size": 0.0012} for q in ("poor", "improved")]
    + [{"kind": "locking", "formulation": f, "tets": 6000}
       for f in ("constant_strain", "nodal_pressure")],
    "full": [{"kind": "courant", "C": c}
             for c in (0.3, 0.6, 0.9, 1.0, 1.2, 1.4, 1.6, 1.7, 1.8, 1.9, 2.0, 2.2, 2.5, 3.0)]
    # The limit on two finer meshes of the same rod (rod_rebound's 12k and 36k targets).
    + [{"kind": "courant", "C": c, "tets": n} for n in (12000, 36000)
       for c in (1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 2.0)]
    # The plain tet on the three meshes (its C* is lower: 1.0-1.3).
    + [{"kind": "courant", "C": c, "tets": n, "formulation": "constant_strain"}
       for n in (4000, 12000, 36000) for c in (1.0, 1.2, 1.4)]
    # The viscosity off, close around C*: nodal_pressure on the 2.6k-tet mesh (C* 1.852), the
    # plain tet on the 30.6k one (C* 1.015).
    + [{"kind": "courant", "C": c, "viscosity": False} for c in (1.80, 1.83, 1.84, 1.86, 1.87, 1.90)]
    + [{"kind": "courant", "C": c, "tets": 36000, "formulation": "constant_strain",
        "viscosity": False} for c in (1.0, 1.02, 1.03, 1.05)]
    + [{"kind": "viscosity", "on": on, "cells": n} for on in (True, False) for n in (100, 200, 400)]
    + [{"kind": "mesh", "quality": q, "size": s} for s in (0.0012, 0.0008)
       for q in ("poor", "improved")]
    + [{"kind": "locking", "formulation": f, "tets": n}
       for f in ("constant_strain", "nodal_pressure") for n in (6000, 20000)],
}


def run_name(p):
    k = p["kind"]
    if k == "courant":
        n = p.get("tets", COURANT_TETS)
        return (f"courant_{p['C']:g}" + ("" if n == COURANT_TETS else f"_{n // 1000}k")
                + ("_cst" if p.get("formulation") == "constant_strain" else "")
                + ("" if p.get("viscosity", True) else "_nov"))
    if k == "viscosity":
        return f"visc_{'on' if p['on'] else 'off'}_N{p['cells']}"
    if k == "mesh":
        return f"gmsh_{p['quality']}_{p['size'] * 1e3:g}mm"
    f = "cst" if p["formulation"] == "constant_strain" else "np"
    return f"taylor_j2_{p['tets'] // 1000}k_{f}"


def series_name(p):
    k = p["kind"]
    if k == "courant":
        band = "C <= 1, documented stable" if p["C"] <= 1.0 else "C > 1"
        n = p.get("tets", COURANT_TETS)
        plain = ", plain tet" if p.get("formulation") == "constant_strain" else ""
        visc = "" if p.get("viscosity", True) else ", viscosity off"
        return (f"Courant sweep, {band} (elastic rod end-on, target {n // 1000}k tets"
                f"{plain}{visc})")
    if k == "viscosity":
        return f"Cu 1000 m/s shock, viscosity {'on' if p['on'] else 'off'}"
    if k == "mesh":
        return f"rod on a Gmsh mesh, {p['quality']}"
    return f"J2 Taylor bar, {p['formulation']}"


_SPECTRAL = {}  # (mesh file digest, formulation) -> (C*, tet count)


def spectral_limit(mesh_path, formulation):
    """C* of the rod's mesh (spectral.critical_courant with rod_rebound's material), computed
    once per mesh and formulation in this process; also the tet count."""
    key = (hashlib.sha1(Path(mesh_path).read_bytes()).hexdigest(), formulation)
    if key not in _SPECTRAL:
        nodes, tets, _ = read_msh(mesh_path)
        index = {tag: i for i, tag in enumerate(nodes)}
        X = np.array(list(nodes.values()))
        T = np.array([[index[a] for a in t] for t in tets])
        c_star = spectral.critical_courant(X, T, ROD.RHO0, ROD.K, ROD.G, formulation)[0]
        _SPECTRAL[key] = (c_star, len(T))
    return _SPECTRAL[key]


def courant(ctx, p):
    # The rod_rebound end-on rod on its quick mesh (or a finer one of its full tier).
    n = p.get("tets", COURANT_TETS)
    formulation = p.get("formulation", "nodal_pressure")
    shape_p = {"kind": "axial", "tets": n}
    L, R = ROD.ROD["L"], ROD.ROD["R"]
    shape = ctx.write_scene(ROD.HERE / "shape.yaml.in", name="shape.yaml",
                            a=f"[0, 0, {ROD.GAP:g}]", b=f"[0, 0, {ROD.GAP + L:.17g}]",
                            radius=f"{R:.17g}", gap=f"{ROD.GAP:g}", target_tets=n)
    _, cpu_mesh, wall_mesh = ctx.call(["reactor3d", "mesh", shape, "-o", ctx.run_dir / "rod.msh"])
    res = ROD.measure(ctx, shape_p, "rod.msh", cpu_mesh, wall_mesh, courant=p["C"],
                      allow_blowup=True, formulation=formulation,
                      viscosity=VISC_ON if p.get("viscosity", True) else VISC_OFF)
    C = p["C"]
    c_star, ntet = spectral_limit(ctx.run_dir / "rod.msh", formulation)

    band = SPECTRAL_BAND if p.get("viscosity", True) else SPECTRAL_BAND_UNDAMPED

    def predicted(q, stable):
        """The spectral limit, and the outcome against it beyond the band."""
        q["spectral_limit"] = (c_star, float("nan"))
        if abs(C / c_star - 1.0) > band:
            q["outcome_as_predicted"] = (1.0 if stable == (C < c_star) else 0.0, 1.0)
        return q

    if "blew_up" in res:
        detected = res["blew_up"] is not None and "element" in res["blew_up"]
        q = {"clean_outcome": (1.0 if detected else 0.0, 1.0)}
        if C <= 1.0:
            q["stable"] = (0.0, 1.0)
        res.update({"quantities": predicted(q, False), "h": None, "tets": ntet, "cycles": None,
                    "note": res["blew_up"]})
        (ctx.run_dir / "outcome.json").write_text(json.dumps({"C": C, "blew_up": res["blew_up"],
                                                              "spectral_limit": c_star}))
        return res
    q = res["quantities"]
    energy = r3dverif.read_energy(ctx.run_dir / "out" / "energy.jsonl")
    dt_mean = energy[-1]["t"] / energy[-1]["cycle"]
    ok = (abs(q["energy_balance"][0]) < 1e-3 and
          abs(q["contact_time"][0] / q["contact_time"][1] - 1.0) < 0.05)
    out = {"clean_outcome": (1.0 if ok else 0.0, 1.0),
           "contact_time": q["contact_time"], "mid_stress": q["mid_stress"],
           "energy_balance": q["energy_balance"], "dt_mean": (dt_mean, float("nan"))}
    if C <= 1.0:
        out["stable"] = (1.0, 1.0)
    res["quantities"] = predicted(out, ok)
    res["h"] = None
    (ctx.run_dir / "outcome.json").write_text(json.dumps({"C": C, "blew_up": None,
                                                          "dt_mean": dt_mean,
                                                          "spectral_limit": c_star}))
    return res


def viscosity(ctx, p):
    V = 1000.0
    exact = ctx.impact("Cu", "Cu", V)["target"]
    up, P, Us = exact["up"], exact["P"], exact["Us"]
    t = FRACTION * LENGTH / Us
    h = LENGTH / p["cells"]
    scene = ctx.write_scene(HERE / "shock.yaml.in", half_velocity=f"{V / 2:.17g}",
                            length=f"{LENGTH:g}", width=f"{h:.17g}", cells=p["cells"],
                            end_time=f"{t:.17g}", viscosity=VISC_ON if p["on"] else VISC_OFF)
    out, cpu, wall, fom = ctx.solve(scene)
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    X = frames[0]["position"][:, 0]
    last = frames[-1]
    t = last["time"]
    u = last["velocity"][:, 0] + V / 2
    Xs = Us * t
    conn = mesh["connectivity"]
    Xe = X[conn].mean(axis=1)
    # Behind the shock: from the interface to 8 cells behind the exact front (the front itself,
    # smeared over a few cells, is not ringing).
    behind = (X > 0.0) & (X < Xs - 8 * h)
    ringing = float(np.abs(u[behind] - up).max() / up)
    wine = (Xe > 0.15 * Xs) & (Xe < 0.75 * Xs)
    P_plateau = float(last["pressure"][wine].mean())
    energy = r3dverif.read_energy(out / "energy.jsonl")
    planes = np.unique(np.round(X / h).astype(int))
    prof = {"X_over_Xs": [float(k * h / Xs) for k in planes if k >= 0],
            "u_over_up": [float(u[np.round(X / h).astype(int) == k].mean() / up)
                          for k in planes if k >= 0]}
    (ctx.run_dir / "profile.json").write_text(json.dumps(prof))
    return {"quantities": {"ringing_up": (ringing, 0.0), "plateau_P": (P_plateau, P),
                           "energy_balance": (energy[-1]["total_error_rel"], 0.0)},
            "h": h, "cpu_s": cpu, "wall_s": wall, "tets": len(conn), "cycles": fom.get("cycles")}


def gmsh_mesh(ctx, p):
    L, R = ROD.ROD["L"], ROD.ROD["R"]
    geo = ctx.write_scene(HERE / "rod.geo.in", name="rod.geo", radius=f"{R:.17g}",
                          length=f"{L:.17g}", gap=f"{ROD.GAP:g}", size=f"{p['size']:g}")
    rc, so, se, cpu_mesh, wall_mesh = ctx.call_status(
        [GMSH, "-3", "-format", "msh41", "-o", ctx.run_dir / "poor.msh", geo])
    if rc != 0:
        raise r3dverif.RunError(f"gmsh exited {rc}: {se[-500:]}")
    mesh_file = "poor.msh"
    if p["quality"] == "improved":
        _, c2, w2 = ctx.call(["reactor3d", "mesh", "improve", ctx.run_dir / "poor.msh", "-o",
                              ctx.run_dir / "improved.msh"])
        cpu_mesh, wall_mesh = cpu_mesh + c2, wall_mesh + w2
        mesh_file = "improved.msh"
    qout, _, _ = ctx.call(["reactor3d", "mesh", "quality", ctx.run_dir / mesh_file, "--json"])
    quality = json.loads(qout[qout.index("{"):])
    res = ROD.measure(ctx, {"kind": "axial", "tets": 0}, mesh_file, cpu_mesh, wall_mesh)
    energy = r3dverif.read_energy(ctx.run_dir / "out" / "energy.jsonl")
    q = res["quantities"]
    res["quantities"] = {"contact_time": q["contact_time"], "mid_stress": q["mid_stress"],
                         "restitution": q["restitution"], "energy_balance": q["energy_balance"],
                         "dt_initial": (energy[0]["dt"], float("nan")),
                         "dt_mean": (energy[-1]["t"] / energy[-1]["cycle"], float("nan")),
                         "q_min": (quality["q_min"], float("nan")),
                         "min_dihedral_deg": (quality["min_dihedral_deg"], float("nan"))}
    return res


def locking(ctx, p):
    return TAYLOR.run(ctx, {"tets": p["tets"], "formulation": p["formulation"]})


def run(ctx, p):
    return {"courant": courant, "viscosity": viscosity, "mesh": gmsh_mesh,
            "locking": locking}[p["kind"]](ctx, p)


def plot(out, records):
    """The four charts: stability_courant.png, stability_viscosity.png, stability_mesh.png,
    stability_locking.png (from the records; the viscosity chart adds the velocity profiles
    when the runs' profile.json are at OUT/runs/stability/)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    by = {}
    for r in records:
        by.setdefault((r["run"], r["quantity"]), r)
    runs = list(dict.fromkeys(r["run"] for r in records))

    def val(run, q):
        r = by.get((run, q))
        return None if r is None else r["value"]

    # Courant sweep.
    cr = [r for r in runs if r.startswith("courant_")]
    if cr:
        fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 3.8))

        def sweep(run):  # courant_<C>[_<n>k][_cst][_nov] -> (C, mesh, formulation, viscosity)
            m = re.fullmatch(r"courant_([0-9.]+)(?:_([0-9]+k))?(_cst)?(_nov)?", run)
            return float(m.group(1)), (f"target {m.group(2) or '4k'} tets"
                                       + (", plain tet" if m.group(3) else "")
                                       + (", viscosity off" if m.group(4) else ""))
        series = list(dict.fromkeys(sweep(run)[1] for run in cr))
        colours = dict(zip(series, ("b", "g", "m", "c", "tab:orange", "tab:brown", "k", "r")))
        rows = {s_: 0.8 ** i for i, s_ in enumerate(series)}  # crosses do not hide each other
        for run in cr:
            C, label = sweep(run)
            col = colours[label]
            ct = by.get((run, "contact_time"))
            if ct is None:
                a1.plot(C, rows[label], "x", color=col, ms=12, mew=2)
                a2.axvline(C, color=col, ls=":", lw=0.8)
                continue
            bad = val(run, "clean_outcome") == 0  # finished, but wrong: undetected
            a1.plot(C, abs(ct["rel_error"]), "s" if bad else "o", color=col,
                    mfc="none" if bad else col)
            a2.plot(C, val(run, "dt_mean") * 1e9, "s" if bad else "o", color=col,
                    mfc="none" if bad else col)
        for label, col in colours.items():
            limits = [val(run, "spectral_limit") for run in cr if sweep(run)[1] == label]
            limits = [c for c in limits if c is not None]
            if limits:  # the mesh's spectral limit C* (spectral.py), dashed
                a1.axvline(limits[0], color=col, ls="--", lw=1.0)
            a2.plot([], [], "o", color=col,
                    label=label + (f", C* = {limits[0]:.3f}" if limits else ""))
        a2.legend(fontsize=6)
        # Every run against its mesh's C*: stable below 1, detected blow-up above.
        for run in cr:
            C, label = sweep(run)
            c_star = val(run, "spectral_limit")
            if c_star is None:
                continue
            finished = by.get((run, "contact_time")) is not None
            bad = finished and val(run, "clean_outcome") == 0  # finished, but wrong
            a3.plot(C / c_star, series.index(label),
                    ("s" if bad else "o") if finished else "x", color=colours[label],
                    mfc="none" if bad else colours[label], ms=7 if finished else 10, mew=2)
        a3.axvline(1.0, color="k", lw=1.0)
        for edge in (1.0 - SPECTRAL_BAND, 1.0 + SPECTRAL_BAND):
            a3.axvline(edge, color="gray", ls=":", lw=0.8)
        for edge in (1.0 - SPECTRAL_BAND_UNDAMPED, 1.0 + SPECTRAL_BAND_UNDAMPED):
            a3.axvline(edge, color="gray", ls="--", lw=0.6)  # the viscosity-off runs' band
        a3.set_yticks(range(len(series)))
        a3.set_yticklabels(series, fontsize=6)
        a3.set_xlabel("C / C* (o finished and right, □ finished but wrong, x blow-up detected)")
        a3.grid(True, axis="x", alpha=0.3)
        a1.set_yscale("log")
        a1.set_xlabel("Courant number")
        a1.set_ylabel("|contact time error|")
        a1.set_title("o stable, □ finished but wrong (undetected), x blow-up detected; "
                     "dashed: the spectral limit C*", fontsize=8)
        a1.axvline(1.0, color="gray", ls="-", lw=0.5)
        a1.grid(True, which="both", alpha=0.3)
        a2.set_xlabel("Courant number")
        a2.set_ylabel("mean time step, ns (dotted: blew up)")
        a2.grid(True, alpha=0.3)
        fig.suptitle("Courant sweep: elastic rod end-on; the stability limit and its detection")
        fig.tight_layout()
        fig.savefig(out / "stability_courant.png", dpi=100)
        plt.close(fig)
    # Viscosity off/on.
    vr = [r for r in runs if r.startswith("visc_")]
    if vr:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
        for on in ("on", "off"):
            pts = sorted((by[(r, "ringing_up")]["h"], by[(r, "ringing_up")]["value"])
                         for r in vr if f"_{on}_" in r)
            a1.loglog([x[0] for x in pts], [x[1] for x in pts], "o-", label=f"viscosity {on}")
        a1.set_xlabel("h, m")
        a1.set_ylabel("max |u - up| / up behind the shock")
        a1.legend()
        a1.grid(True, which="both", alpha=0.3)
        for run in vr:
            f = out / "runs" / "stability" / run / "profile.json"
            if "_N200" in run and f.exists():
                prof = json.loads(f.read_text())
                a2.plot(prof["X_over_Xs"], prof["u_over_up"], "-", label=run)
        a2.set_xlabel("X / X_shock (Lagrangian)")
        a2.set_ylabel("u / up (exact: 1 behind, 0 ahead)")
        a2.set_xlim(0, 1.3)
        a2.legend(fontsize=7)
        a2.grid(True, alpha=0.3)
        fig.suptitle("Artificial viscosity off/on: post-shock ringing (Cu 1000 m/s, 1D)")
        fig.tight_layout()
        fig.savefig(out / "stability_viscosity.png", dpi=100)
        plt.close(fig)
    # Poor vs improved mesh.
    mr = [r for r in runs if r.startswith("gmsh_")]
    if mr:
        fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
        labels = [r.replace("gmsh_", "") for r in mr]
        cols = ["tab:red" if "poor" in r else "tab:green" for r in mr]
        axes[0].bar(labels, [val(r, "dt_mean") * 1e9 for r in mr], color=cols)
        axes[0].set_ylabel("mean time step, ns")
        axes[1].bar(labels, [val(r, "q_min") for r in mr], color=cols)
        axes[1].set_ylabel("minimum element quality")
        axes[2].bar(labels, [100 * abs(by[(r, "mid_stress")]["rel_error"]) for r in mr],
                    color=cols, label="mid stress")
        axes[2].plot(labels, [100 * abs(by[(r, "contact_time")]["rel_error"]) for r in mr],
                     "ko", label="contact time")
        axes[2].set_ylabel("|error|, %")
        axes[2].legend(fontsize=7)
        for ax in axes:
            ax.tick_params(axis="x", labelsize=7, rotation=20)
            ax.grid(True, axis="y", alpha=0.3)
        fig.suptitle("Poor (Gmsh, unoptimised) against improved (reactor3d mesh improve) mesh")
        fig.tight_layout()
        fig.savefig(out / "stability_mesh.png", dpi=100)
        plt.close(fig)
    # Locking.
    lr = [r for r in runs if r.startswith("taylor_j2_")]
    if lr:
        fig, ax = plt.subplots(figsize=(7, 3.8))
        x = np.arange(len(lr))
        ax.bar(x - 0.2, [100 * by[(r, "impact_face_radius")]["rel_error"] for r in lr], 0.4,
               label="impact-face radius")
        ax.bar(x + 0.2, [100 * by[(r, "final_length")]["rel_error"] for r in lr], 0.4,
               label="final length")
        ax.set_xticks(x)
        ax.set_xticklabels([r.replace("taylor_j2_", "") for r in lr], fontsize=8)
        ax.axhline(0, color="k", lw=0.8)
        ax.set_ylabel("error against the converged codes, %")
        ax.legend(fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        fig.suptitle("Volumetric locking: J2 Taylor bar, plain tet (cst) vs nodal_pressure (np)")
        fig.tight_layout()
        fig.savefig(out / "stability_locking.png", dpi=100)
        plt.close(fig)
