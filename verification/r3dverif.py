"""Shared plumbing of the verification matrix: running the binaries (with their CPU time), reading
results.h5, the report and the error-vs-cost charts. Used by run_matrix.py and the cases' case.py.
"""
import csv
import io
import math
import os
import resource
import shutil
import string
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def parse_fom(stdout):
    """The `FOM key=value ...` line of a `reactor3d run` stdout as {key: float} ({} if none)."""
    fom = {}
    for line in stdout.splitlines():
        if line.startswith("FOM "):
            for kv in line.split()[1:]:
                k, v = kv.split("=")
                fom[k] = float(v)
    return fom


def finish_lf_chart(fig, a1, a2, title1, title2, path, fontsize=8):
    """The common end of the Taylor series' Lf/L0 charts (computed and measured against speed
    in a1, the relative error in a2): zero line, labels, titles, legends, grid, saved to path."""
    a2.axhline(0, color="k", lw=0.6)
    a1.set_xlabel("impact speed (m/s)")
    a1.set_ylabel("Lf / L0")
    a1.set_title(title1, fontsize=9)
    a1.legend(fontsize=fontsize)
    a2.set_xlabel("impact speed (m/s)")
    a2.set_ylabel("Lf/L0 relative error (%)")
    a2.set_title(title2, fontsize=9)
    a2.legend(fontsize=fontsize)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


# nodal_pressure's element_weight of the weighted series of the Taylor cases (chosen on
# taylor_j2_227, see its README; applied unchanged to taylor_cu, and the only setting of
# taylor_gust).
ELEMENT_WEIGHT = 0.1


def formulation_keys(p, indent=4):
    """The body's `formulation:` value for a run's parameters, with nodal_pressure's
    `element_weight` line when the run sets "weight" (a scene template writes
    `formulation: ${formulation}`)."""
    w = p.get("weight")
    if w is None:
        return p["formulation"]
    if p["formulation"] != "nodal_pressure":
        raise ValueError(f"weight {w} needs formulation nodal_pressure, not {p['formulation']}")
    return f"{p['formulation']}\n{' ' * indent}element_weight: {w:g}"


def formulation_suffix(p):
    """Run-name suffix of a formulation: '' for nodal_pressure, '_cst' for the plain tet, '_w0.1'
    for nodal_pressure with element_weight 0.1."""
    if p["formulation"] != "nodal_pressure":
        return "_cst"
    return f"_w{p['weight']:g}" if p.get("weight") is not None else ""


def formulation_series(p):
    """Series name of a formulation: 'nodal_pressure', 'constant_strain' or
    'nodal_pressure w=0.1'."""
    w = p.get("weight")
    return p["formulation"] + (f" w={w:g}" if w is not None else "")


def mesh_taylor_bar(ctx, L0, R0, target_tets, gap):
    """Meshes the Taylor bar (a cylinder of length L0 and radius R0, its impact face gap above the
    wall; `cases/taylor_cu/shape.yaml.in`) into RUN_DIR/bar.msh; returns (cpu_s, wall_s)."""
    shape = ctx.write_scene(ROOT / "verification" / "cases" / "taylor_cu" / "shape.yaml.in",
                            name="shape.yaml", diameter=f"{2 * R0:g}", length=f"{L0:g}",
                            gap=f"{gap:g}", top=f"{gap + L0:.17g}", radius=f"{R0:.17g}",
                            target_tets=target_tets)
    _, cpu, wall = ctx.call(["reactor3d", "mesh", shape, "-o", ctx.run_dir / "bar.msh"])
    return cpu, wall


class Checks:
    """The identity checks of a case's own test script: each call prints a `[ measured ]` line
    and records a miss; finish() prints the verdict and exits 1 when one missed."""

    def __init__(self, name):
        self.name, self.failures = name, []

    def __call__(self, what, got, want, tol):
        ok = abs(got - want) <= tol
        print(f"[ measured ] {what}: {got:.8g} (expected {want:.8g}, tolerance {tol:g})"
              f"{'' if ok else '  FAILED'}")
        if not ok:
            self.failures.append(what)

    def finish(self):
        print(f"{self.name}:", "FAILED " + ", ".join(self.failures) if self.failures else "pass")
        sys.exit(1 if self.failures else 0)


class RunError(RuntimeError):
    """A binary failed (non-zero exit, missing output); the message carries its stderr tail."""


def richardson(hs, fs):
    """Extrapolated value and observed order from three (h, f), h decreasing (generalised
    Richardson with unequal ratios, order by bisection); None when not monotone."""
    (h1, h2, h3), (f1, f2, f3) = hs, fs
    d21, d32 = f2 - f1, f3 - f2
    if d21 == 0 or d32 == 0 or (d21 > 0) != (d32 > 0):
        return None

    def g(p):
        return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p) - d21 / d32

    lo, hi = 0.05, 8.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    return f3 + d32 * h3 ** p / (h2 ** p - h3 ** p), p


def json_default(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return str(x)


class Context:
    """Where the binaries are and where a run writes."""

    def __init__(self, work_root, threads=1):
        build = Path(os.environ.get("R3D_BUILD_DIR", ROOT / "build"))
        self.bin = build / "bin"
        self.work_root = Path(work_root)
        self.threads = threads
        self.run_dir = self.work_root

    def check_binaries(self):
        for b in ("reactor3d", "eos-lab", "r3d-axisym"):
            if not (self.bin / b).exists():
                raise SystemExit(f"run_matrix: {self.bin / b} not found; build it "
                                 f"(cmake --build build --target reactor3d eos-lab r3d-axisym) or set "
                                 f"R3D_BUILD_DIR to the build directory")

    def for_run(self, case, run):
        c = Context.__new__(Context)
        c.bin, c.work_root, c.threads = self.bin, self.work_root, self.threads
        c.run_dir = self.work_root / case / run
        if c.run_dir.exists():
            shutil.rmtree(c.run_dir)
        c.run_dir.mkdir(parents=True)
        return c

    def call_status(self, args, cwd=None):
        """Runs bin/args[0] (or an absolute program) with args[1:] and does not raise on a
        non-zero exit: returns (returncode, stdout, stderr, cpu_s, wall_s), the CPU time of the
        child (user + system, from getrusage)."""
        prog = Path(args[0]) if Path(str(args[0])).is_absolute() else self.bin / args[0]
        cmd = [str(prog)] + [str(x) for x in args[1:]]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return p.returncode, p.stdout, p.stderr, cpu, wall

    def call(self, args, stdout_file=None):
        """Runs bin/args[0] with args[1:]; returns (stdout, cpu_s, wall_s) with the CPU time of
        the child (user + system, from getrusage)."""
        cmd = [str(self.bin / args[0])] + [str(x) for x in args[1:]]
        rc, stdout, stderr, cpu, wall = self.call_status(args)
        p = subprocess.CompletedProcess(cmd, rc, stdout, stderr)
        if p.returncode != 0:
            tail = "\n".join(p.stderr.strip().splitlines()[-5:])
            raise RunError(f"{' '.join(cmd)} exited {p.returncode}: {tail}")
        if stdout_file:
            Path(stdout_file).write_text(p.stdout)
        return p.stdout, cpu, wall

    def impact(self, flyer, target, velocity):
        """eos-lab impact with the Steinberg Mie-Grueneisen EOS: dict role -> {up, P, Us, rho}."""
        out, _, _ = self.call(["eos-lab", "impact", flyer, target, "--velocity", velocity,
                               "--eos", "mie_gruneisen"])
        rows = list(csv.DictReader(io.StringIO(out)))
        res = {}
        for r in rows:
            role = "flyer" if float(r["role"]) == 0 else "target"
            res[role] = {k: float(r[k]) for k in ("up", "P", "Us", "rho")}
        if set(res) != {"flyer", "target"}:
            raise RunError(f"eos-lab impact gave no flyer/target rows: {out[:200]}")
        return res

    def write_scene(self, template, name="scene.yaml", **params):
        text = string.Template(Path(template).read_text()).substitute(**params)
        p = self.run_dir / name
        p.write_text(text)
        return p

    def solve(self, scene):
        """reactor3d run SCENE -o RUN_DIR/out; returns (out dir, cpu_s, wall_s, fom dict)."""
        out = self.run_dir / "out"
        stdout, cpu, wall = self.call(["reactor3d", "run", scene, "-o", out, "--threads",
                                       self.threads], stdout_file=self.run_dir / "stdout.txt")
        if not (out / "results.h5").exists():
            raise RunError(f"{out / 'results.h5'} was not written")
        return out, cpu, wall, parse_fom(stdout)


def read_frames(h5path):
    """results.h5 -> (mesh dict, list of frames as dicts of numpy arrays with 'time')."""
    import h5py
    import numpy as np
    frames = []
    with h5py.File(h5path, "r") as f:
        mesh = {"connectivity": np.array(f["/mesh/connectivity"]),
                "material": np.array(f["/mesh/material"])}
        for k in sorted(f["/frames"].keys()):
            g = f["/frames"][k]
            fr = {n: np.array(g[n]) for n in g.keys()}
            fr["time"] = float(g.attrs["time"])
            frames.append(fr)
    return mesh, frames


def read_energy(path):
    import json
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def fmt(x, digits=4):
    if x is None:
        return ""
    if isinstance(x, float) and not math.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def write_report(path, tier, threads, records, orders, total_s, source="not recorded"):
    how = (f"Regenerated by `verification/run_matrix.py --{tier} --report-only` from the stored "
           f"results.json (the runs' own figures, re-checked against the current tolerances)."
           if total_s is None else
           f"Generated by `verification/run_matrix.py --{tier} --threads {threads}` in "
           f"{total_s:.0f} s of wall time.")
    lines = [f"# Verification matrix report ({tier} tier)", "",
             how + " CPU seconds are the user + system time of the solver (and mesher) processes.",
             f"Source: {source}.",
             "Error = value − reference; rel. error = error / |reference|. A blank tolerance means "
             "the run is reported, not asserted.", ""]
    lines += cost_table(records)
    for case in dict.fromkeys(r["case"] for r in records):
        rs = [r for r in records if r["case"] == case]
        notes = {}
        lines += [f"## {case}", "",
                  "| run | h (m) | tets | cycles | quantity | value | reference | rel. error | "
                  "tolerance | pass | CPU s |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            p = "" if r["pass"] is None else ("yes" if r["pass"] else "**NO**")
            if r.get("known_failure"):
                gate = (f"{r['gate']:.3g} (abs)" if r.get("tol_kind") == "abs"
                        and r["reference"] != 0 else f"{100 * r['gate']:.3g} %")
                p = (f"known failure¹ (gate {gate}: "
                     f"{'yes' if r['gate_pass'] else '**NO**'})")
                notes.setdefault(r["quantity"], r["known_failure"])
            lines.append(f"| {r['run']} | {fmt(r['h'])} | {r['tets'] or ''} | "
                         f"{int(r['cycles']) if r['cycles'] else ''} | {r['quantity']} | "
                         f"{fmt(r['value'], 6)} | {fmt(r['reference'], 6)}{ref_mark(r)} | "
                         f"{rel_text(r)} | {tol_text(r)} | "
                         f"{p} | {r['cpu_s']:.2f} |")
        for q, why in notes.items():
            lines += ["", f"¹ {q}: {why}"]
        if any(r.get("reference_note") for r in rs):
            lines += ["", "ᴿ a computed reference, not a published one: a Richardson "
                      "extrapolation over a series' three resolutions (or its finest run where "
                      "the three are not monotone), or a reference solver's run "
                      "(verification/axisym); which, with the observed order or the solver's "
                      "resolution: `reference_note` in `results.json`"]
        os_ = [o for o in orders if o["case"] == case]
        if os_:
            lines += ["", "| quantity | series | from → to | observed order | min | pass |",
                      "|---|---|---|---|---|---|"]
            for o in os_:
                p = "" if o.get("pass") is None else ("yes" if o["pass"] else "**NO**")
                span = (f"{o['from']} … {o['to']} (least-squares fit)" if o.get("fitted")
                        else f"{o['from']} → {o['to']}")
                lines.append(f"| {o['quantity']} | {o['series']} | {span} | "
                             f"{fmt(o['order'], 3)} | {fmt(o.get('min_order'))} | {p} |")
        lines += ["", f"![quantities against h]({case}_quantities.png)",
                  f"![error against CPU time]({case}_error_vs_cost.png)", ""]
    lines += cheapest_table(records)
    Path(path).write_text("\n".join(lines) + "\n")


def ref_mark(r):
    return "ᴿ" if r.get("reference_note") else ""


def rel_text(r):
    ref = r["reference"]
    if ref is None or not math.isfinite(ref):
        return "n/a (reported)"
    if r.get("tol_kind") == "abs" and ref != 0:  # a norm (reference 0) reads as a percentage
        return f"{r['error']:+.4g} (abs)"
    return f"{100 * r['rel_error']:+.3f} %"


def tol_text(r):
    if r["tolerance"] is None:
        return ""
    if r.get("tol_kind") == "abs" and r["reference"] != 0:
        return f"{fmt(r['tolerance'], 3)} (abs)"
    return fmt(100 * r["tolerance"], 3) + " %"


def within(r, tol, kind):
    ref = r["reference"]
    if ref is None or not math.isfinite(ref):
        return False
    if kind == "abs" or ref == 0:
        return abs(r["error"]) <= tol
    return abs(r["rel_error"]) <= tol


def cost_table(records):
    """Per case: the number of runs, their CPU seconds in all, and the dearest run; then the
    matrix's total. A run's CPU time is on each of its records, so runs are counted once."""
    runs = dict(((r["case"], r["run"]), r["cpu_s"]) for r in records)
    lines = ["## Cost", "", "| case | runs | CPU s | dearest run | its CPU s |",
             "|---|---|---|---|---|"]
    for case in dict.fromkeys(c for c, _ in runs):
        mine = {run: cpu for (c, run), cpu in runs.items() if c == case}
        dear = max(mine, key=mine.get)
        lines.append(f"| {case} | {len(mine)} | {sum(mine.values()):.1f} | {dear} | "
                     f"{mine[dear]:.1f} |")
    lines.append(f"| all | {len(runs)} | {sum(runs.values()):.1f} | | |")
    return lines + [""]


def cheapest_table(records):
    """Per case and asserted quantity: the cheapest run (CPU s) whose error meets the quantity's
    tolerance, whichever runs the tolerance is asserted at ("model no more than a scene needs")."""
    lines = ["## Cheapest run meeting each tolerance", "",
             "| case | series | quantity | tolerance | cheapest run within it | its error | CPU s |",
             "|---|---|---|---|---|---|---|"]
    seen = dict.fromkeys((r["case"], r["series"], r["quantity"]) for r in records)
    for case, series, q in seen:
        rs = [r for r in records
              if r["case"] == case and r["series"] == series and r["quantity"] == q]
        tols = [r["tolerance"] for r in rs if r["tolerance"] is not None]
        if not tols:
            continue
        tol = tols[0]
        first = next(r for r in rs if r["tolerance"] is not None)
        kind = first.get("tol_kind") or "rel"
        ok = [r for r in rs if within(r, tol, kind)]
        if ok:
            best = min(ok, key=lambda r: r["cpu_s"])
            lines.append(f"| {case} | {series} | {q} | {tol_text(first)} | {best['run']} | "
                         f"{rel_text(best)} | {best['cpu_s']:.2f} |")
        else:
            lines.append(f"| {case} | {series} | {q} | {tol_text(first)} | none of the runs "
                         f"| | |")
    return lines + [""]


def plot_error_vs_cost(out, records):
    """Per case: |rel. error| against CPU seconds (log-log), one line per quantity and series,
    the Pareto front of each quantity marked; and one summary chart of the whole matrix."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def series_lines(ax, rs):
        keys = dict.fromkeys((r["quantity"], r["series"]) for r in rs)
        for q, s in keys:
            pts = sorted((r["cpu_s"], abs(r["rel_error"])) for r in rs
                         if r["quantity"] == q and r["series"] == s and r["rel_error"] != 0
                         and math.isfinite(r["rel_error"]))
            if not pts:
                continue
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=s)
            front, best = [], float("inf")
            for c, e in pts:  # sorted by cost: a point is on the front if it beats all cheaper
                if e < best:
                    front.append((c, e))
                    best = e
            ax.loglog([p[0] for p in front], [p[1] for p in front], "k+", ms=12)
        ax.set_xlabel("CPU time per run, s")
        ax.set_ylabel("|relative error|")
        ax.grid(True, which="both", alpha=0.3)

    out = Path(out)
    cases = list(dict.fromkeys(r["case"] for r in records))
    for case in cases:
        rs = [r for r in records if r["case"] == case]
        qs = list(dict.fromkeys(r["quantity"] for r in rs))
        ncol = min(3, len(qs))
        nrow = (len(qs) + ncol - 1) // ncol
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
        for ax, q in zip(axes.flat, qs):
            series_lines(ax, [r for r in rs if r["quantity"] == q])
            ax.set_title(q, fontsize=9)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
        for ax in list(axes.flat)[len(qs):]:
            ax.axis("off")
        fig.suptitle(f"{case}: |relative error| against CPU time (+ = Pareto front)")
        fig.tight_layout()
        fig.savefig(out / f"{case}_error_vs_cost.png", dpi=110)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(8, 6))
    for case in cases:
        rs = [r for r in records if r["case"] == case]
        rs = [r for r in rs if math.isfinite(r["rel_error"])]
        ax.loglog([r["cpu_s"] for r in rs], [abs(r["rel_error"]) or 1e-16 for r in rs], "o",
                  label=case, alpha=0.7)
    ax.set_xlabel("CPU time per run, s")
    ax.set_ylabel("|relative error| of each compared quantity")
    ax.set_title("verification matrix: error against cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "matrix_error_vs_cost.png", dpi=110)
    plt.close(fig)


def plot_quantities(out, records):
    """Per case: each compared quantity against the mesh size h, per series, with its reference
    (dashed) and the tolerance band (shaded) where one is asserted; <case>_quantities.png."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    for case in dict.fromkeys(r["case"] for r in records):
        rs = [r for r in records if r["case"] == case and r.get("h")]
        qs = list(dict.fromkeys(r["quantity"] for r in rs))
        if not qs:
            continue
        ncol = min(3, len(qs))
        nrow = (len(qs) + ncol - 1) // ncol
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.4 * nrow), squeeze=False)
        for ax, q in zip(axes.flat, qs):
            norm = all(r["reference"] == 0 for r in rs if r["quantity"] == q)
            for s in dict.fromkeys(r["series"] for r in rs if r["quantity"] == q):
                pts = sorted(((r["h"], abs(r["value"]) if norm else r["value"], r["reference"],
                               r["tolerance"]) for r in rs
                              if r["quantity"] == q and r["series"] == s), key=lambda p: p[0])
                line, = ax.semilogx([p[0] for p in pts], [p[1] for p in pts], "o-", label=s)
                ref = pts[0][2]
                if ref is None or not math.isfinite(ref):
                    continue
                if ref != 0:
                    ax.axhline(ref, color=line.get_color(), ls="--", lw=0.8)
                tol = [(r["tolerance"], r.get("tol_kind")) for r in rs if r["quantity"] == q
                       and r["series"] == s and r["tolerance"] is not None]
                if tol and ref != 0:
                    band = tol[0][0] if tol[0][1] == "abs" else tol[0][0] * abs(ref)
                    ax.axhspan(ref - band, ref + band, color=line.get_color(), alpha=0.1)
            if norm:
                ax.set_yscale("log")  # a norm or an error: its convergence reads as a slope
            ax.set_title(f"|{q}|" if norm else q, fontsize=9)
            ax.set_xlabel("h, m")
            ax.grid(True, which="both", alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
        for ax in list(axes.flat)[len(qs):]:
            ax.axis("off")
        fig.suptitle(f"{case}: measured (o) against reference (dashed), tolerance shaded")
        fig.tight_layout()
        fig.savefig(out / f"{case}_quantities.png", dpi=100)
        plt.close(fig)


def taylor_measure(out, L0, R0):
    """The Taylor bar's final shape from a run's last frame (lengths in m): Lf = max z - min z of
    the nodes, Df = twice the largest node distance from the axis (the foot), W = twice the
    largest radius of the nodes within h/2 of 0.2 L0 above the impact face, with h the edge of a
    regular tet of the mean element volume (NaN when no node is in that band: a bar flattened to
    less than 0.2 L0, as the hot Gust bars run to rest); and the final over the initial kinetic
    energy."""
    import numpy as np
    mesh, frames = read_frames(out / "results.h5")
    ntet = len(mesh["connectivity"])
    vol = math.pi * R0 * R0 * L0
    h = (6.0 * math.sqrt(2.0) * vol / ntet) ** (1.0 / 3.0)
    x = frames[-1]["position"]
    z = x[:, 2]
    zmin = z.min()
    axis = x[:, :2].mean(axis=0)
    r = np.hypot(x[:, 0] - axis[0], x[:, 1] - axis[1])
    energy = read_energy(out / "energy.jsonl")
    m = {"Lf": float(z.max() - zmin), "Df": float(2.0 * r.max()), "h": h, "tets": ntet,
         "ke_fraction": energy[-1]["kinetic"] / energy[0]["kinetic"],
         "height": z - zmin, "radius": r}
    m["W"] = 2.0 * outer_radius_at(m, 0.2 * L0)
    return m


def outer_radius_at(m, height):
    """The largest node radius within h/2 of `height` above the impact face (m: taylor_measure's
    result); NaN when no node is in that band."""
    band = abs(m["height"] - height) < 0.5 * m["h"]
    return float(m["radius"][band].max()) if band.any() else float("nan")


def taylor_profile_errors(m, R0, path):
    """The final outer profile against a digitized one (`path`: rows radius_mm,
    axial_position_from_impact_face_mm; its closing points at radius 0 are skipped): at each
    digitized height z_i the computed radius is outer_radius_at(m, z_i) (m: taylor_measure's
    result). Returns (RMS, max) of r_computed - r_digitized over the points, each over R0
    (dimensionless). A height above the computed bar (an empty band) counts as radius 0."""
    import numpy as np
    d = np.loadtxt(path, comments="#")
    d = d[d[:, 0] > 0] * 1e-3
    diffs = np.array([np.nan_to_num(outer_radius_at(m, z_ref), nan=0.0) - r_ref
                      for r_ref, z_ref in d])
    return float(np.sqrt(np.mean(diffs ** 2)) / R0), float(np.abs(diffs).max() / R0)


def taylor_reference(path, velocity, fields):
    """The Taylor test at this speed from a reference CSV (lines starting with # are comments):
    dict of the row's `fields` as floats (an empty cell is NaN). RunError naming the file and
    the speeds it has if no row matches."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    for r in rows:
        if float(r["U_m_s"]) == velocity:
            return {k: float(r[k]) if r[k] else float("nan") for k in fields}
    raise RunError(f"{path} has no test at {velocity} m/s "
                   f"(speeds: {', '.join(r['U_m_s'] for r in rows)})")
