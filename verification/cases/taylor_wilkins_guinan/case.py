"""The Wilkins & Guinan (1973) copper Taylor series: final length over initial length Lf/L0 at
six impact speeds (89-210 m/s), computed with the taylor_cu case's scene (Johnson-Cook OFHC Cu,
rigid frictionless wall, locking-free tets). See README.md."""
import math
from pathlib import Path

import r3dverif

HERE = Path(__file__).resolve().parent
TEMPLATES = HERE.parent / "taylor_cu"  # scene.yaml.in is taylor_cu's
REFERENCE = r3dverif.ROOT / "data/reference/taylor/cu_wilkins_guinan_1973.csv"
GAP = 1.0e-6  # m between the impact face and the wall at t = 0
END_TIME = 1.0e-4  # s; the bar is at rest by then (asserted: final kinetic energy < 1 %)
SPEEDS = (89.0, 123.0, 153.0, 183.0, 204.0, 210.0)  # m/s, every test of the series

RUNS = {
    "quick": [{"velocity": v, "tets": 3000} for v in SPEEDS],
    "full": [{"velocity": v, "tets": n} for v in SPEEDS for n in (3000, 6000, 20000, 60000)],
}


def run_name(p):
    return f"{p['velocity']:g}ms_{p['tets'] // 1000}k"


def series_name(p):
    return f"{p['velocity']:g} m/s"


def reference(velocity):
    """The Wilkins & Guinan test at this speed: dict of the CSV row (lengths in mm; Df and W
    only at 210 m/s, NaN elsewhere)."""
    return r3dverif.taylor_reference(REFERENCE, velocity, ("D0_mm", "L0_mm", "U_m_s", "T0_K",
                                                           "Lf_mm", "Lf_over_L0", "Df_mm", "W_mm"))


def run(ctx, p):
    ref = reference(p["velocity"])
    L0, R0 = ref["L0_mm"] * 1e-3, ref["D0_mm"] * 0.5e-3
    cpu_mesh, wall_mesh = r3dverif.mesh_taylor_bar(ctx, L0, R0, p["tets"], GAP)
    scene = ctx.write_scene(TEMPLATES / "scene.yaml.in", velocity=f"{p['velocity']:g}",
                            T0=f"{ref['T0_K']:g}", end_time=f"{END_TIME:g}",
                            formulation="nodal_pressure")
    out, cpu, wall, fom = ctx.solve(scene)
    m = r3dverif.taylor_measure(out, L0, R0)  # the same extraction as taylor_cu's
    Lf, Df, W, ke_fraction = m["Lf"], m["Df"], m["W"], m["ke_fraction"]
    q = {"Lf_over_L0": (Lf / L0, ref["Lf_over_L0"]), "Lf": (Lf * 1e3, ref["Lf_mm"]),
         "final_kinetic_fraction": (ke_fraction, 0.0)}
    if math.isfinite(ref["Df_mm"]):  # the 210 m/s test's footprint and bulge (reported)
        q["Df"] = (Df * 1e3, ref["Df_mm"])
        q["W"] = (W * 1e3, ref["W_mm"])
    return {"quantities": q, "h": m["h"], "cpu_s": cpu + cpu_mesh, "wall_s": wall + wall_mesh,
            "tets": m["tets"], "cycles": fom.get("cycles")}


def plot(out, records):
    """taylor_wilkins_guinan_lf.png: Lf/L0 against speed, computed (per mesh) and measured, and
    the relative error per speed with the tolerance band."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rs = [r for r in records if r["quantity"] == "Lf_over_L0"]
    if not rs:
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    v_ref = sorted({float(r["series"].split()[0]) for r in rs})
    ref = {float(r["series"].split()[0]): r["reference"] for r in rs}
    a1.plot(v_ref, [ref[v] for v in v_ref], "ks-", mfc="none", label="Wilkins & Guinan 1973")
    meshes = sorted({r["run"].split("_")[1] for r in rs}, key=lambda m: int(m[:-1]))
    for i, m in enumerate(meshes):
        pts = sorted((float(r["series"].split()[0]), r["value"], r["rel_error"], r["tets"])
                     for r in rs if r["run"].endswith("_" + m))
        tets = pts[0][3]
        a1.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=f"C{i}",
                label=f"Reactor3D, target {m} ({tets} tets)")
        a2.plot([p[0] for p in pts], [100 * p[2] for p in pts], "o-", color=f"C{i}",
                label=f"target {m}")
    tol = next((r["tolerance"] for r in rs if r["tolerance"] is not None), None)
    if tol:
        a2.axhspan(-100 * tol, 100 * tol, color="g", alpha=0.15,
                   label=f"tolerance ±{100 * tol:g} %")
    r3dverif.finish_lf_chart(fig, a1, a2,
                             "Cu Taylor bars: final length (JC OFHC Cu, frictionless wall)",
                             "computed − measured, relative",
                             Path(out) / "taylor_wilkins_guinan_lf.png")
    plt.close(fig)
