"""Taylor anvil test of OFHC copper (Johnson & Cook 1983) against the measured final length,
footprint diameter and bulge diameter. See README.md."""
import json
from pathlib import Path

import numpy as np
import yaml

import r3dverif

HERE = Path(__file__).resolve().parent
REFERENCE = r3dverif.ROOT / "data/reference/taylor/cu_ofhc_johnson_cook_1983.csv"
# Digitized final profiles of the 130 and 146 m/s specimens (no 190 m/s one is published there).
PROFILES = r3dverif.ROOT / "data/reference/taylor/profiles"
GAP = 1.0e-6  # m between the impact face and the wall at t = 0
END_TIME = 1.0e-4  # s; the bar is at rest by then (checked: final kinetic energy)

NP = {"formulation": "nodal_pressure"}
NPW = {"formulation": "nodal_pressure", "weight": r3dverif.ELEMENT_WEIGHT}
CST = {"formulation": "constant_strain"}

# Every speed with both element formulations (and the weighted locking-free series) on three
# meshes.
RUNS = {
    # The quick tier's 146 m/s bar exercises the profile comparison (130 and 146 m/s have one).
    "quick": [dict(velocity=190.0, tets=6000, **f) for f in (NP, NPW)]
    + [dict(velocity=146.0, tets=6000, **NP)],
    "full": [dict(velocity=v, tets=n, **f) for f in (NP, NPW, CST)
             for v in (190.0, 146.0, 130.0) for n in (6000, 20000, 60000)],
}
# The same bars in the axisymmetric Q1/P0 reference solver (verification/axisym): another element
# family and code on the same model, this many square cells across the radius.
RUNS["quick"] += [{"velocity": 190.0, "axisym": 8}]
# 32 cells cost ~5 min of CPU at 190 m/s (the foot's wall layer sets the step), so the slower
# bars stop at 16.
RUNS["full"] += [{"velocity": 190.0, "axisym": n} for n in (8, 16, 32)]
RUNS["full"] += [{"velocity": v, "axisym": n} for v in (146.0, 130.0) for n in (8, 16)]
MATERIAL = r3dverif.ROOT / "eos_lab/materials/Cu.yaml"


def run_name(p):
    if "axisym" in p:
        return f"{p['velocity']:g}ms_axisym_{p['axisym']}"
    return f"{p['velocity']:g}ms_{p['tets'] // 1000}k{r3dverif.formulation_suffix(p)}"


def series_name(p):
    if "axisym" in p:
        return f"{p['velocity']:g} m/s axisym Q1/P0"
    return f"{p['velocity']:g} m/s {r3dverif.formulation_series(p)}"


def reference(velocity):
    """The Johnson & Cook (1983) test at this speed: dict of the CSV row (lengths in mm)."""
    return r3dverif.taylor_reference(REFERENCE, velocity,
                                     ("D0_mm", "L0_mm", "U_m_s", "T0_K", "Lf_mm", "Df_mm", "W_mm"))


def material_constants():
    """The constants of eos_lab/materials/Cu.yaml that the axisymmetric scene needs (the 3D
    scene reads the same file through `file: Cu`)."""
    with open(MATERIAL) as f:
        mat = yaml.safe_load(f)
    v = lambda block, key: block[key]["value"]
    mg, st = mat["mie_gruneisen"], mat["strength"]
    jc = st["johnson_cook"]
    if v(mg, "S2") != 0 or v(mg, "S3") != 0:
        raise r3dverif.RunError(f"{MATERIAL}: the axisymmetric solver has no S2, S3 terms")
    out = {k: v(mg, k) for k in ("C0", "S1", "gamma0", "b")}
    out.update({k: v(jc, k) for k in ("A", "B", "n", "C", "eps_dot0", "m", "Tm", "Tr")})
    out.update(G0=v(st, "G0"), rho0=v(mat["ambient"], "rho0"), cp=v(mat["ambient"], "cp"))
    return out


def run_axisym(ctx, p, ref):
    """The bar in r3d-axisym, measured as the tets are (r3dverif.outer_radius_at with h the
    cell edge R0 / cells)."""
    L0, R0 = ref["L0_mm"] * 1e-3, ref["D0_mm"] * 0.5e-3
    scene = ctx.write_scene(HERE / "axisym.yaml.in", name="axisym.yaml", R0=f"{R0:.9g}",
                            L0=f"{L0:.9g}", velocity=f"{p['velocity']:g}",
                            cells_radial=p["axisym"], end_time=f"{END_TIME:g}",
                            T0=f"{ref['T0_K']:g}",
                            **{k: f"{x:.9g}" for k, x in material_constants().items()})
    nodes = ctx.run_dir / "nodes.csv"
    stdout, cpu, wall = ctx.call(["r3d-axisym", scene, "--threads", ctx.threads,
                                  "-o", ctx.run_dir / "result.json", "--nodes", nodes])
    res = json.loads(stdout)
    xy = np.loadtxt(nodes, delimiter=",", skiprows=1)
    r, z = xy[:, 2], xy[:, 3]
    h = R0 / p["axisym"]
    m = {"Lf": float(z.max() - z.min()), "Df": float(2.0 * r.max()), "h": h,
         "height": z - z.min(), "radius": r}
    m["W"] = 2.0 * r3dverif.outer_radius_at(m, 0.2 * L0)
    q = {"Lf": (m["Lf"] * 1e3, ref["Lf_mm"]), "Df": (m["Df"] * 1e3, ref["Df_mm"]),
         "W": (m["W"] * 1e3, ref["W_mm"]),
         "final_kinetic_fraction": (res["kinetic_J"] / res["kinetic0_J"], 0.0)}
    profile = PROFILES / f"cu_ofhc_jc1983_{p['velocity']:g}ms_profile.dat"
    if profile.exists():
        rms, worst = r3dverif.taylor_profile_errors(m, R0, profile)
        q["profile_rms"] = (rms, 0.0)
        q["profile_max"] = (worst, 0.0)
    return {"quantities": q, "h": h, "cpu_s": cpu, "wall_s": wall, "tets": None,
            "cycles": res["cycles"]}


def run(ctx, p):
    ref = reference(p["velocity"])
    if "axisym" in p:
        return run_axisym(ctx, p, ref)
    L0, R0 = ref["L0_mm"] * 1e-3, ref["D0_mm"] * 0.5e-3
    cpu_mesh, wall_mesh = r3dverif.mesh_taylor_bar(ctx, L0, R0, p["tets"], GAP)
    scene = ctx.write_scene(HERE / "scene.yaml.in", velocity=f"{p['velocity']:g}",
                            T0=f"{ref['T0_K']:g}", end_time=f"{END_TIME:g}",
                            formulation=r3dverif.formulation_keys(p))
    out, cpu, wall, fom = ctx.solve(scene)
    m = r3dverif.taylor_measure(out, L0, R0)
    Lf, Df, W, ke_fraction = m["Lf"], m["Df"], m["W"], m["ke_fraction"]
    q = {"Lf": (Lf * 1e3, ref["Lf_mm"]), "Df": (Df * 1e3, ref["Df_mm"]),
         "W": (W * 1e3, ref["W_mm"]), "final_kinetic_fraction": (ke_fraction, 0.0)}
    profile = PROFILES / f"cu_ofhc_jc1983_{p['velocity']:g}ms_profile.dat"
    if profile.exists():
        # The whole shape: radius differences at the digitized heights, over R0 (norms,
        # reference 0, reported).
        rms, worst = r3dverif.taylor_profile_errors(m, R0, profile)
        q["profile_rms"] = (rms, 0.0)
        q["profile_max"] = (worst, 0.0)
    return {"quantities": q, "h": m["h"], "cpu_s": cpu + cpu_mesh, "wall_s": wall + wall_mesh,
            "tets": m["tets"], "cycles": fom.get("cycles")}
