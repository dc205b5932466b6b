#!/usr/bin/python3
"""taylor_j2_227's finalize on made-up records: with three axisym runs whose radii follow
R(h) = R_inf + c h^2 exactly, every tet run gets a radius_vs_axisym record whose reference is
R_inf (Richardson recovers it and the order 2), the same value as its impact_face_radius, and
the axisym runs get none; a second finalize replaces them; with two axisym runs nothing is
added."""
import importlib.util
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))
spec = importlib.util.spec_from_file_location("j2case", HERE / "case.py")
case = importlib.util.module_from_spec(spec)
spec.loader.exec_module(case)


def rec(run, series, quantity, value, h):
    return {"case": "taylor_j2_227", "run": run, "series": series, "quantity": quantity,
            "value": value, "reference": 7.22, "h": h, "cpu_s": 1.0, "tolerance": None,
            "pass": None}


R_inf, c = 7.36, 3.0e4  # mm, mm/m^2
hs = [4.0e-4, 2.0e-4, 1.0e-4]
records = [rec(f"axisym_{n}", "axisym Q1/P0", "impact_face_radius", R_inf + c * h * h, h)
           for n, h in zip((8, 16, 32), hs)]
records += [rec("60k", "nodal_pressure", "impact_face_radius", 7.373, 5.5e-4),
            rec("60k_w0.1", "nodal_pressure w=0.1", "impact_face_radius", 7.305, 5.5e-4)]
case.finalize(records)
derived = [r for r in records if r["quantity"] == "radius_vs_axisym"]
fail = []
if sorted(r["run"] for r in derived) != ["60k", "60k_w0.1"]:
    fail.append(f"derived runs {[r['run'] for r in derived]}")
for r in derived:
    if not math.isclose(r["reference"], R_inf, rel_tol=1e-9):
        fail.append(f"{r['run']}: reference {r['reference']} against {R_inf}")
    if "order 2.00" not in r["reference_note"]:
        fail.append(f"{r['run']}: note {r['reference_note']!r}")
base = {r["run"]: r["value"] for r in records if r["quantity"] == "impact_face_radius"}
fail += [f"{r['run']}: value changed" for r in derived if r["value"] != base[r["run"]]]
# Idempotent: finalize on records that already hold derived ones (a stored results.json
# re-checked with --report-only) replaces them.
n_all = len(records)
case.finalize(records)
if len(records) != n_all:
    fail.append(f"a second finalize changed {n_all} records to {len(records)}")
two = [r for r in records if r["quantity"] == "impact_face_radius"][1:]
n_before = len(two)
case.finalize(two)
if len(two) != n_before:
    fail.append("records added with two axisym runs")
if fail:
    sys.exit("test_against_axisym: " + "; ".join(fail))
print("test_against_axisym: ok")
