#!/usr/bin/python3
"""Resolution study of the model reactor's failure and fragments (issue 8): markdown tables.

    scripts/resolution_study.py --run LABEL OUT_DIR [LOG ...] [--run ...] [--times 25,50,100,685]

Each --run names one resolution: its output directory (results.h5, fragments.jsonl,
energy.jsonl, as written by `reactor3d run`; DIR1+DIR2 for a run continued with `--restart ...
-o DIR2`, whose records and frames are merged) and the run's log file(s) (the `first failure of
material ...` and `mesh: ...` lines; for a restarted run give the first segment's log, which has
them). Prints to stdout, for every run side by side:
  - the mesh (tets, h, mass, elements and mass per material) and the first failure per
    material (time, cause, cycle, position r, z);
  - for each requested time t (µs; the frame within 1 µs of it, else "–"): cycle, K/E0 (energy
    line nearest the frame), the top face's mean velocity and drop (its nodes within 1 mm of the
    highest at t = 0), failed fraction per material and of the bottom cover (--cover)
    (`alive` of results.h5 over the element count, checked against fragments.jsonl), mass in
    particles, particle count, median particle mass and median initial element mass, mesh
    pieces and the largest, the fragment mass histogram by decade (fragments.jsonl: particles
    and mesh pieces);
  - per material at each time: particles, their mass and its share of the material's mass,
    the median and 10-90 % range of the particle mass, and the median element mass of the
    material.
With --history, instead, one table per run with a row per frame: the bottom cover's and each
material's failed fraction, the mass in particles and K/E0. Element masses are the initial
density times the initial volume of each tet (frame 0). Reads with Debian's python3-h5py,
python3-numpy, python3-yaml; nothing is written.
"""
import argparse
import json
import math
import os
import re
import sys

import h5py
import numpy as np
import yaml

FAIL_RE = re.compile(r"first failure of material (\S+): element (\d+) \((\w+)\) at "
                     r"\(([^)]*)\) m, t = ([0-9.eE+-]+) s, cycle (\d+)")
MESH_RE = re.compile(r"geometry .*: (\d+) nodes, (\d+) tets \(h = ([0-9.eE+-]+) m\)")


def read_jsonl(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def parse_logs(paths):
    first, mesh = {}, None
    for p in paths:
        with open(p, errors="replace") as f:
            for line in f:
                m = FAIL_RE.search(line)
                if m and m.group(1) not in first:
                    x, y, z = (float(v) for v in m.group(4).split(","))
                    first[m.group(1)] = dict(t=float(m.group(5)), cause=m.group(3),
                                             cycle=int(m.group(6)), r=math.hypot(x, y), z=z)
                m = MESH_RE.search(line)
                if m and mesh is None:
                    mesh = dict(nodes=int(m.group(1)), tets=int(m.group(2)), h=float(m.group(3)))
    return first, mesh


def merge_records(lists):
    """The records of several segments by time; a time already seen is skipped."""
    seen, out = set(), []
    for records in lists:
        for r in records:
            if r["t"] not in seen:
                seen.add(r["t"])
                out.append(r)
    return sorted(out, key=lambda r: r["t"])


def tet_volumes(pos, tets):
    a, b, c, d = (pos[tets[:, i]] for i in range(4))
    return np.abs(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6.0


class Run:
    def __init__(self, label, out, logs, cover_r, cover_z):
        self.label, self.out = label, out
        self.first, self.mesh = parse_logs(logs)
        # OUT_DIR may be segments DIR1+DIR2+... (a run continued with --restart -o DIR2): their
        # energy and fragment records and frames are merged (the earliest record of a time wins).
        dirs = out.split("+")
        self.energy = merge_records(read_jsonl(os.path.join(d, "energy.jsonl")) for d in dirs)
        self.frags = merge_records(read_jsonl(os.path.join(d, "fragments.jsonl")) for d in dirs)
        files = [h5py.File(os.path.join(d, "results.h5"), "r") for d in dirs]
        self.h5 = files[0]
        scene = yaml.safe_load(self.h5["scene"][()].decode())
        self.names = list(scene["materials"].keys())
        p = scene.get("particles") or {}
        self.faces = bool(p.get("faces", True))
        self.mat = self.h5["mesh/material"][:].astype(np.int64)
        tets = self.h5["mesh/connectivity"][:].astype(np.int64)
        # The first frame is the initial state (a restart's output keeps the frames before it).
        f0 = self.h5["frames"][sorted(self.h5["frames"].keys())[0]]
        if float(f0.attrs.get("time", 0.0)) != 0.0:
            print(f"warning: {label}: the first frame is at t = {f0.attrs['time']} s, "
                  "not 0: element masses from it", file=sys.stderr)
        pos0 = f0["position"][:]
        self.elem_mass = f0["density"][:] * tet_volumes(pos0, tets)
        self.z0 = pos0[:, 2]
        self.top = pos0[:, 2] > pos0[:, 2].max() - 1e-3  # the top face's nodes
        c = pos0[tets].mean(axis=1)  # initial centroids
        be = self.names.index("Be") if "Be" in self.names else -1
        self.cover = (self.mat == be) & (np.hypot(c[:, 0], c[:, 1]) < cover_r) & (c[:, 2] < cover_z)
        self.frames = {}
        for f in files:
            for g in f["frames"].values():
                self.frames.setdefault(float(g.attrs["time"]), g)

    def frame(self, t_us):
        best = min(self.frames, key=lambda t: abs(t - t_us * 1e-6))
        return (best, self.frames[best]) if abs(best - t_us * 1e-6) < 1e-6 else (None, None)

    def frag_record(self, t):
        best = min(self.frags, key=lambda r: abs(r["t"] - t)) if self.frags else None
        return best if best is not None and abs(best["t"] - t) < 1e-9 else None

    def energy_line(self, t):
        return min(self.energy, key=lambda r: abs(r["t"] - t)) if self.energy else None

    def stats(self, t_us):
        t, g = self.frame(t_us)
        if g is None:
            return None
        s = dict(t=t, cycle=int(g.attrs.get("cycle", -1)))
        e0 = self.energy[0]["kinetic"] if self.energy else float("nan")
        e = self.energy_line(t)
        s["K"] = e["kinetic"] / e0 if e else float("nan")
        s["K_cycle"] = e["cycle"] if e else -1
        failed = g["alive"][:] < 0.5
        s["failed"] = {n: (int(np.count_nonzero(failed & (self.mat == i))),
                           int(np.count_nonzero(self.mat == i)))
                       for i, n in enumerate(self.names)}
        s["top_v"] = float(g["velocity"][:, 2][self.top].mean())
        s["top_drop"] = float((self.z0 - g["position"][:, 2])[self.top].mean())
        s["cover"] = (int(np.count_nonzero(failed & self.cover)), int(np.count_nonzero(self.cover)))
        pp = g.get("particles")
        count = int(pp.attrs.get("count", 0)) if pp is not None else 0
        pm = pp["mass"][:] if count else np.zeros(0)
        pmat = pp["material"][:].astype(np.int64) if count else np.zeros(0, np.int64)
        s["particles"], s["particle_mass"] = count, float(pm.sum())
        s["median_particle"] = float(np.median(pm)) if count else float("nan")
        s["median_element"] = float(np.median(self.elem_mass))
        s["per_material"] = {}
        for i, n in enumerate(self.names):
            sel = pm[pmat == i]
            ms = self.elem_mass[self.mat == i]
            s["per_material"][n] = dict(
                count=len(sel), mass=float(sel.sum()), share=float(sel.sum() / ms.sum()),
                median=float(np.median(sel)) if len(sel) else float("nan"),
                p10=float(np.percentile(sel, 10)) if len(sel) else float("nan"),
                p90=float(np.percentile(sel, 90)) if len(sel) else float("nan"),
                elem=float(np.median(ms)))
        rec = self.frag_record(t)
        s["frag"] = rec
        if rec is not None:  # the two sources must agree
            for n, (k, _) in s["failed"].items():
                if rec["failed_by_material"].get(n, 0) != k:
                    print(f"warning: {self.label} t={t:.4e}: {n} failed {k} in results.h5, "
                          f"{rec['failed_by_material'].get(n)} in fragments.jsonl", file=sys.stderr)
            if rec["particles"] != count:
                print(f"warning: {self.label}: particle counts differ", file=sys.stderr)
        return s


def fmt_mass(m):
    return "–" if not np.isfinite(m) else f"{m:.2e}"


def histogram_row(rec, lo, hi):
    if rec is None:
        return ["–"] * (hi - lo)
    h = rec["mass_histogram"]
    counts = {h["log10_kg_lo"] + i: c for i, c in enumerate(h["counts"])}
    return [str(counts.get(d, 0)) for d in range(lo, hi)]


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def print_history(runs, materials):
    for r in runs:
        rows = []
        for t in sorted(r.frames):
            s = r.stats(t * 1e6)
            rows.append([f"{t * 1e6:.2f}", str(s["cycle"]),
                         f"{100 * s['cover'][0] / max(s['cover'][1], 1):.1f}"] +
                        ["–" if n not in s["failed"] else
                         f"{100 * s['failed'][n][0] / s['failed'][n][1]:.1f}" for n in materials] +
                        [f"{s['particle_mass']:.1f}", f"{s['K']:.4f}"])
        print(f"\n### {r.label}: every frame\n")
        print(table(["t, µs", "cycle", "cover failed, %"] + [f"{n} failed, %" for n in materials] +
                    ["mass in particles, kg", "K/E0"], rows))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--run", nargs="+", action="append", required=True,
                    metavar="ARG",
                    help="one run: LABEL OUT_DIR [LOG ...] (its label, output directory, logs)")
    ap.add_argument("--times", default="25,50,100,685", help="times in µs (comma separated)")
    ap.add_argument("--history", action="store_true",
                    help="instead: every frame of each run (failed fractions, particle mass)")
    ap.add_argument("--cover", default="0.13,0.065", metavar="R,Z",
                    help="bottom cover: Be elements whose initial centroid has r < R, z < Z (m)")
    args = ap.parse_args()
    runs = []
    cover_r, cover_z = (float(v) for v in args.cover.split(","))
    for r in args.run:
        if len(r) < 2:
            sys.exit("resolution_study: --run needs LABEL OUT_DIR [LOG ...]")
        runs.append(Run(r[0], r[1], r[2:], cover_r, cover_z))
    labels = [r.label for r in runs]
    materials = []
    for r in runs:
        materials += [n for n in r.names if n not in materials]
    if args.history:
        print_history(runs, materials)
        return

    rows = [["tets (h)"] + [f"{len(r.mat):,} ({r.mesh['h'] * 1e3:.1f} mm)".replace(",", " ")
                            if r.mesh else f"{len(r.mat):,}".replace(",", " ") for r in runs],
            ["mass (initial)"] + [f"{r.elem_mass.sum():.1f} kg" for r in runs],
            ["particle face contact"] + ["on" if r.faces else "off" for r in runs]]
    for n in materials:
        rows.append([f"{n}: elements, mass (initial)"] + [
            "–" if n not in r.names else
            f"{np.count_nonzero(r.mat == r.names.index(n))}, "
            f"{r.elem_mass[r.mat == r.names.index(n)].sum():.1f} kg" for r in runs])
    for n in materials:
        row = [f"first {n} failure: t, cause (cycle), r, z"]
        for r in runs:
            f = r.first.get(n)
            row.append("–" if f is None else
                       f"{f['t'] * 1e6:.2f} µs, {f['cause']} ({f['cycle']}), "
                       f"r = {f['r'] * 1e3:.1f} mm, z = {f['z'] * 1e3:.1f} mm")
        rows.append(row)
    print("### Mesh and first failures\n")
    print(table([""] + labels, rows))

    lo, hi = None, None  # the decades any histogram covers, the same rows for every time
    all_stats = {}
    for t_us in (float(v) for v in args.times.split(",")):
        st = [r.stats(t_us) for r in runs]
        all_stats[t_us] = st
        for s in st:
            if s and s["frag"]:
                h = s["frag"]["mass_histogram"]
                top = h["log10_kg_lo"] + len(h["counts"])
                lo = h["log10_kg_lo"] if lo is None else min(lo, h["log10_kg_lo"])
                hi = top if hi is None else max(hi, top)
    if lo is None:
        lo, hi = 0, 0
    for t_us, st in all_stats.items():
        def cell(fn, st=st):
            return ["–" if s is None else fn(s) for s in st]
        rows = [["frame t (cycle)"] + cell(lambda s: f"{s['t'] * 1e6:.2f} µs ({s['cycle']})"),
                ["K/E0 (energy line's cycle)"] + cell(lambda s: f"{s['K']:.4f} ({s['K_cycle']})")]
        for n in materials:
            rows.append([f"{n} failed"] + cell(
                lambda s, n=n: "–" if n not in s["failed"] else
                f"{100 * s['failed'][n][0] / s['failed'][n][1]:.1f} % "
                f"({s['failed'][n][0]} of {s['failed'][n][1]})"))
        cover = f"bottom cover (Be, r < {cover_r * 1e3:g} mm, z < {cover_z * 1e3:g} mm) failed"
        rows.append([cover] + cell(
            lambda s: f"{100 * s['cover'][0] / max(s['cover'][1], 1):.1f} % "
                      f"({s['cover'][0]} of {s['cover'][1]})"))
        rows.append(["top face (nodes within 1 mm of the highest): v_z; drop"] + cell(
            lambda s: f"{s['top_v']:.1f} m/s; {s['top_drop'] * 1e3:.1f} mm"))
        rows += [["mass in particles"] + cell(lambda s: f"{s['particle_mass']:.1f} kg"),
                 ["particles; median particle mass"] + cell(
                     lambda s: f"{s['particles']}; {fmt_mass(s['median_particle'])} kg"),
                 ["median element mass (initial)"] + cell(
                     lambda s: f"{fmt_mass(s['median_element'])} kg"),
                 ["mesh pieces; largest"] + cell(
                     lambda s: "–" if s["frag"] is None else
                     f"{s['frag']['mesh_pieces']}; {s['frag']['largest_kg']:.1f} kg")]
        print(f"\n### t = {t_us:g} µs\n")
        print(table([""] + labels, rows))
        print("\nFragment mass histogram (particles and mesh pieces), counts per decade:\n")
        dec = [f"1e{d}–1e{d + 1} kg" for d in range(lo, hi)]
        print(table(["decade"] + labels,
                    [[dec[i]] + [histogram_row(s["frag"] if s else None, lo, hi)[i] for s in st]
                     for i in range(hi - lo)]))
        rows = []
        for n in materials:
            rows.append([n] + cell(
                lambda s, n=n: "–" if n not in s["per_material"] else
                "{c}, {m:.2f} kg ({sh:.1f} %); {md} ({p10}–{p90}); {el}".format(
                    c=s["per_material"][n]["count"], m=s["per_material"][n]["mass"],
                    sh=100 * s["per_material"][n]["share"],
                    md=fmt_mass(s["per_material"][n]["median"]),
                    p10=fmt_mass(s["per_material"][n]["p10"]),
                    p90=fmt_mass(s["per_material"][n]["p90"]),
                    el=fmt_mass(s["per_material"][n]["elem"]))))
        print(f"\nParticles per material at {t_us:g} µs: count, mass (share of the material's "
              "mass); median particle mass (10–90 %), kg; median element mass of the material, "
              "kg:\n")
        print(table(["material"] + labels, rows))


if __name__ == "__main__":
    main()
