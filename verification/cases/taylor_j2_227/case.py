"""The 227 m/s J2 copper-bar benchmark (numerical) against other codes' converged final
impact-face radius and final length. See README.md."""
import csv
import json
import math
from pathlib import Path

import numpy as np

import r3dverif

HERE = Path(__file__).resolve().parent
REFERENCE = r3dverif.ROOT / "data/reference/taylor/cu_bar_227ms_code_benchmark.csv"
L0, R0, GAP = 0.0324, 0.0032, 1.0e-6  # m
WEIGHT = r3dverif.ELEMENT_WEIGHT  # nodal_pressure's element_weight of the weighted series

RUNS = {
    "quick": [{"tets": 6000, "formulation": "nodal_pressure"},
              {"tets": 6000, "formulation": "nodal_pressure", "weight": WEIGHT}],
    # Four meshes of each formulation (6k, 10k, 20k, 60k targets), the finest run last. On the
    # 60k mesh the step falls to 2.3e-9 s (the foot's layer on the wall flattens): 26 260 cycles,
    # 178 s of CPU for nodal_pressure and 75 s for the plain tet (full report of 870bd2c).
    "full": [dict(tets=n, **f) for n in (6000, 10000, 20000, 60000)
             for f in ({"formulation": "constant_strain"}, {"formulation": "nodal_pressure"},
                       {"formulation": "nodal_pressure", "weight": WEIGHT})],
}
# The same bar in the axisymmetric Q1/P0 reference solver (verification/axisym), square cells,
# this many across the radius (32 cells: 180 187 cycles, 653 s of CPU; the axis element on the
# wall flattens and sets the step).
RUNS["quick"] += [{"axisym": 8}]
RUNS["full"] += [{"axisym": n} for n in (8, 16, 32)]


def run_name(p):
    if "axisym" in p:
        return f"axisym_{p['axisym']}"
    return f"{p['tets'] // 1000}k{r3dverif.formulation_suffix(p)}"


def series_name(p):
    if "axisym" in p:
        return "axisym Q1/P0"
    return r3dverif.formulation_series(p)


def reference():
    """(final impact-face radius, final length) in mm: Foulk et al. 2021's converged radius and
    the composite-tet length of the benchmark file."""
    with open(REFERENCE) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    radius = length = None
    for r in rows:
        if r["quantity"] == "final impact-face radius" and r["reference"].startswith("Foulk"):
            radius = float(r["value_mm"])
        if r["quantity"].startswith("final length (composite tet"):
            length = float(r["value_mm"])
    if radius is None or length is None:
        raise r3dverif.RunError(f"{REFERENCE}: Foulk radius or composite-tet length not found")
    return radius, length


def run_axisym(ctx, p):
    """The bar in r3d-axisym: the impact face's rim radius and the length, as for the tets."""
    ref_radius, ref_length = reference()
    scene = ctx.write_scene(HERE / "axisym.yaml.in", name="axisym.yaml",
                            cells_radial=p["axisym"])
    stdout, cpu, wall = ctx.call(["r3d-axisym", scene, "--threads", ctx.threads,
                                  "-o", ctx.run_dir / "result.json",
                                  "--profile", ctx.run_dir / "profile.csv"])
    res = json.loads(stdout)
    return {"quantities": {"impact_face_radius": (res["face_radius_m"] * 1e3, ref_radius),
                           "final_length": (res["length_m"] * 1e3, ref_length)},
            "h": R0 / p["axisym"], "cpu_s": cpu, "wall_s": wall, "tets": None,
            "cycles": res["cycles"]}


def run(ctx, p):
    if "axisym" in p:
        return run_axisym(ctx, p)
    ref_radius, ref_length = reference()
    cpu_mesh, wall_mesh = r3dverif.mesh_taylor_bar(ctx, L0, R0, p["tets"], GAP)
    scene = ctx.write_scene(HERE / "scene.yaml.in", formulation=r3dverif.formulation_keys(p))
    out, cpu, wall, fom = ctx.solve(scene)
    mesh, frames = r3dverif.read_frames(out / "results.h5")
    ntet = len(mesh["connectivity"])
    h = (6.0 * math.sqrt(2.0) * math.pi * R0 * R0 * L0 / ntet) ** (1.0 / 3.0)
    x0, x = frames[0]["position"], frames[-1]["position"]
    z = x[:, 2]
    axis = x[:, :2].mean(axis=0)
    r = np.hypot(x[:, 0] - axis[0], x[:, 1] - axis[1])
    # The impact face is a material surface: the nodes that were on it at t = 0. Its outer edge
    # can curl off the wall (a lip 0.3 mm high at 16k tets), so the nodes touching the wall at
    # the end are not the face (they gave 6.74 mm there instead of 7.37 mm).
    face = x0[:, 2] < x0[:, 2].min() + 0.05 * h
    radius = float(r[face].max())
    length = float(z.max() - z.min())
    return {"quantities": {"impact_face_radius": (radius * 1e3, ref_radius),
                           "final_length": (length * 1e3, ref_length)},
            "h": h, "cpu_s": cpu + cpu_mesh, "wall_s": wall + wall_mesh, "tets": ntet,
            "cycles": fom.get("cycles")}


# The tets against the independent axisymmetric Q1/P0 code's converged solution of the same
# model (a code-to-code check; the published references stay the goal above).
AGAINST_AXISYM = {"impact_face_radius": "radius_vs_axisym", "final_length": "length_vs_axisym"}


def finalize(records):
    """With three axisym runs (the full tier), each tet run's radius and length are also compared
    with the axisym series' Richardson extrapolation: new records `radius_vs_axisym` and
    `length_vs_axisym` (same values, that reference). Without three, none are added. Derived
    records already there (a stored results.json re-checked with --report-only) are replaced."""
    records[:] = [r for r in records if r["quantity"] not in AGAINST_AXISYM.values()]
    for quantity, derived in AGAINST_AXISYM.items():
        ax = sorted((r for r in records if r["series"] == "axisym Q1/P0"
                     and r["quantity"] == quantity), key=lambda r: -r["h"])
        if len(ax) != 3:
            continue
        ext = r3dverif.richardson([r["h"] for r in ax], [r["value"] for r in ax])
        if ext is None:
            continue
        for r in [r for r in records if r["quantity"] == quantity
                  and not r["series"].startswith("axisym")]:
            d = dict(r, quantity=derived, reference=ext[0], tolerance=None, tol_kind=None,
                     known_failure=None, gate=None, gate_pass=None,
                     reference_note=f"axisym Q1/P0 Richardson extrapolation over "
                                    f"{', '.join(x['run'] for x in ax)} (order {ext[1]:.2f})")
            d["pass"] = None
            records.append(d)
