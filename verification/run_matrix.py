#!/usr/bin/python3
"""The verification matrix: runs every case of verification/cases/ over its resolutions, compares
the measured quantities with their references and tolerances, and writes a report.

    verification/run_matrix.py --quick                  # the CI tier (every case, coarse runs)
    verification/run_matrix.py --full                   # every run of every case
    verification/run_matrix.py --quick --case shock_1d  # one case (repeatable)
    verification/run_matrix.py --full --threads 2 --out out/matrix

Binaries come from build/bin, or from $R3D_BUILD_DIR/bin. Output (default verification/report/):
REPORT.md (per case: the quantities against their references, errors, tolerances, pass/fail, CPU
seconds, observed orders), results.json (one record per compared quantity and run: case, run,
quantity, value, reference, rel_error, tolerance, pass, cpu_s), <case>_error_vs_cost.png and
matrix_error_vs_cost.png, <case>_quantities.png (each quantity against h with its reference and
tolerance). Exit status 0 when every check passes, 1 when one fails, 2 on bad usage.

A case is a directory with case.py (RUNS: tier -> list of run parameter dicts; run(ctx, params) ->
a dict of measured quantities), tolerances.json and README.md; see verification/README.md.
"""
import argparse
import importlib.util
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import r3dverif  # noqa: E402


def load_case(case_dir):
    spec = importlib.util.spec_from_file_location(f"case_{case_dir.name}", case_dir / "case.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    with open(case_dir / "tolerances.json") as f:
        mod.TOLERANCES = json.load(f)
    mod.NAME = case_dir.name
    mod.DIR = case_dir
    return mod


def observed_orders(records, quantity):
    """Observed order between successive resolutions of each series: p = ln(e1/e2)/ln(h1/h2)."""
    series = {}
    for r in records:
        if r["quantity"] == quantity and r.get("h"):
            series.setdefault(r["series"], []).append(r)
    out = []
    for name, rs in series.items():
        rs.sort(key=lambda r: -r["h"])
        for a, b in zip(rs, rs[1:]):
            ea, eb = abs(a["error"]), abs(b["error"])
            p = math.log(ea / eb) / math.log(a["h"] / b["h"]) if ea > 0 and eb > 0 else float("nan")
            out.append({"series": name, "quantity": quantity, "from": a["run"], "to": b["run"],
                        "h_from": a["h"], "h_to": b["h"], "order": p})
    return out


def fitted_orders(records, quantity):
    """Least-squares slope of ln|error| against ln h per series (at least 3 resolutions)."""
    series = {}
    for r in records:
        if r["quantity"] == quantity and r.get("h") and r["error"] != 0:
            series.setdefault(r["series"], []).append(r)
    out = []
    for name, rs in series.items():
        if len(rs) < 3:
            continue
        rs.sort(key=lambda r: -r["h"])
        x = [math.log(r["h"]) for r in rs]
        y = [math.log(abs(r["error"])) for r in rs]
        mx, my = sum(x) / len(x), sum(y) / len(y)
        slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
        out.append({"series": name, "quantity": quantity, "from": rs[0]["run"],
                    "to": rs[-1]["run"], "h_from": rs[0]["h"], "h_to": rs[-1]["h"],
                    "order": slope, "fitted": True})
    return out


def check_case(case, records):
    """Applies tolerances.json: per quantity a relative (or absolute) limit on the error at every
    run or at the finest run of each series, and a lower bound on the observed order."""
    checks = []
    tol = case.TOLERANCES
    specs = [(q, t) for q, ts in tol.get("quantities", {}).items()
             for t in (ts if isinstance(ts, list) else [ts])]
    for q, t in specs:
        # "series_contains": assert only on the series whose name contains it (the others, e.g.
        # a formulation shown to fail, are reported); a list of specs per quantity gives series
        # their own tolerances. A record without a (finite) reference is reported only.
        rs = [r for r in records if r["quantity"] == q
              and t.get("series_contains", "") in r["series"]
              and r["reference"] is not None and math.isfinite(r["reference"])]
        if t.get("at", "all") == "finest":
            finest = {}
            for r in rs:
                if r["series"] not in finest or r["h"] < finest[r["series"]]["h"]:
                    finest[r["series"]] = r
            chosen = set(id(r) for r in finest.values())
        else:
            chosen = set(id(r) for r in rs)
        for r in rs:
            if id(r) not in chosen:
                continue  # reported (tolerance and pass stay None from make_record)
            err = abs(r["rel_error"]) if "rel" in t else abs(r["error"])
            limit = t["rel"] if "rel" in t else t["abs"]
            r["tolerance"] = limit
            r["tol_kind"] = "rel" if "rel" in t else "abs"
            r["pass"] = bool(err <= limit)
            if not r["pass"] and "known_failure" in t:
                # A known miss of the goal carries its reason (STYLE.md 7) and a wider gate that
                # still catches a regression; only the gate counts.
                r["known_failure"] = t["known_failure"]
                r["gate"] = t["gate"]
                r["gate_pass"] = bool(err <= t["gate"])
                checks.append(r["gate_pass"])
            else:
                checks.append(r["pass"])
    orders = []
    for q, t in tol.get("orders", {}).items():
        # Pairwise orders are reported; the asserted one is the least-squares slope of
        # ln|error| against ln h over every resolution of a series (robust to one noisy pair,
        # and it still sees an error floor that bends the curve).
        orders += observed_orders(records, q)
        for o in fitted_orders(records, q):
            o["min_order"] = t["min"]
            o["pass"] = bool(o["order"] >= t["min"])
            checks.append(o["pass"])
            orders.append(o)
    for q in tol.get("report_orders", []):
        orders += observed_orders(records, q)
    return checks, orders


def make_record(case, run, series, quantity, value, reference, res):
    # A run's reference_note may be one note for all its quantities or a dict per quantity.
    note = res.get("reference_note")
    if isinstance(note, dict):
        note = note.get(quantity)
    err = value - reference
    # A norm is reported with reference 0; its rel. error is the (dimensionless) norm.
    rel = err / abs(reference) if reference != 0 else err
    return {"case": case, "run": run, "series": series, "quantity": quantity, "value": value,
            "reference": reference, "error": err, "rel_error": rel, "h": res.get("h"),
            "cpu_s": res["cpu_s"], "wall_s": res.get("wall_s"), "tets": res.get("tets"),
            "cycles": res.get("cycles"), "tolerance": None, "pass": None, "known_failure": None,
            "gate": None, "gate_pass": None, "tol_kind": None,
            "reference_note": note}


def compare_results(other_path, results, threads, report):
    """Compares this run's values with another results.json (same case, run, quantity): the
    solver is meant to be bitwise identical for any thread count. Appends a section to the
    report; returns True when every common value is identical."""
    try:
        with open(other_path) as f:
            other = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"run_matrix: --compare-with needs {other_path}: {e}")
    theirs = {(r["case"], r["run"], r["quantity"]): r["value"] for r in other["records"]}
    rows, same, n = [], 0, 0
    for r in results:
        k = (r["case"], r["run"], r["quantity"])
        if k not in theirs:
            continue
        n += 1
        v, w = r["value"], theirs[k]
        if v == w or (isinstance(v, float) and isinstance(w, float) and math.isnan(v)
                      and math.isnan(w)):
            same += 1
        else:
            rows.append(f"| {k[0]} | {k[1]} | {k[2]} | {w!r} | {v!r} | "
                        f"{(v - w) / abs(w) if w else v - w:+.3g} |")
    lines = ["", f"## {threads} thread(s) against {other_path} ({other.get('threads')} thread(s))",
             "",
             f"{same} of {n} compared values are bitwise identical" +
             (" (the solver's reductions run in a fixed order; runs below 8192 elements or "
              "4096 nodes do not split their loops at all)." if same == n else ":"), ""]
    if rows:
        lines += ["| case | run | quantity | other | this | relative difference |",
                  "|---|---|---|---|---|---|"] + rows
    with open(report, "a") as f:
        f.write("\n".join(lines) + "\n")
    print(f"run_matrix: {same} of {n} values identical to {other_path}")
    return same == n


def source_revision():
    """The checkout's revision, for the report's header: HEAD's short hash, with '+ local
    changes' when the sources differ from it (the report's own files are not counted). The
    binaries are assumed to be built from this checkout."""
    root = HERE.parent
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                "--untracked-files=no", "--", ".", ":!verification/report"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "not a git checkout"
    return f"commit {rev}" + (" + local changes" if dirty else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    tier = ap.add_mutually_exclusive_group()
    tier.add_argument("--quick", action="store_true", help="the CI tier (default)")
    tier.add_argument("--full", action="store_true", help="every run of every case")
    ap.add_argument("--case", action="append", default=[], help="run only this case (repeatable)")
    ap.add_argument("--threads", type=int, default=1, help="threads per solver run [1]")
    ap.add_argument("--out", default=str(HERE / "report"), help="report directory")
    ap.add_argument("--work", default=None, help="run directory [OUT/runs]")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG charts")
    ap.add_argument("--compare-with", metavar="DIR", default=None,
                    help="compare every value with DIR/results.json (e.g. a run with another "
                         "--threads): appended to REPORT.md, exit 1 if any differs")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: re-check OUT/results.json against the current tolerances "
                         "and rewrite the report and charts")
    a = ap.parse_args()
    tier_name = "full" if a.full else "quick"
    if a.threads < 1:
        ap.error(f"--threads must be >= 1, got {a.threads}")

    cases_dir = HERE / "cases"
    known = sorted(p.name for p in cases_dir.iterdir() if (p / "case.py").exists())
    for c in a.case:
        if c not in known:
            ap.error(f"unknown case '{c}'; known cases: {', '.join(known)}")
    names = a.case or known
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    work = Path(a.work) if a.work else out / "runs"
    ctx = r3dverif.Context(work_root=work, threads=a.threads)
    stored = None
    source = source_revision()
    if a.report_only:
        try:
            with open(out / "results.json") as f:
                doc = json.load(f)
            stored = doc["records"]
            source = doc.get("source", "not recorded")
        except (OSError, KeyError, ValueError) as e:
            raise SystemExit(f"run_matrix: --report-only needs {out / 'results.json'}: {e}")
    else:
        ctx.check_binaries()

    all_records, all_orders, summary = [], [], []
    failed = False
    t_start = time.time()
    for name in names:
        case = load_case(cases_dir / name)
        runs = case.RUNS[tier_name]
        records = []
        if stored is not None:
            series = {case.run_name(p): case.series_name(p) for p in runs}
            for r in stored:
                if r["case"] == name and r["run"] in series:
                    records.append(make_record(name, r["run"], series[r["run"]], r["quantity"],
                                               r["value"], r["reference"], r))
            runs = []
            if not records:
                print(f"[{name}] no stored {tier_name}-tier results; skipped")
                continue
        for params in runs:
            run_name = case.run_name(params)
            print(f"[{name}] {run_name} ...", flush=True)
            try:
                res = case.run(ctx.for_run(name, run_name), params)
            except r3dverif.RunError as e:
                print(f"[{name}] {run_name}: FAILED to run: {e}", file=sys.stderr)
                failed = True
                summary.append((name, run_name, "run failed"))
                continue
            for q, (value, reference) in res["quantities"].items():
                records.append(make_record(name, run_name, case.series_name(params), q, value,
                                           reference, res))
            line = ", ".join(f"{q} {v:.6g} (ref {r:.6g}, {100 * (v - r) / abs(r):+.3f}%)"
                             if r != 0 and math.isfinite(r) else f"{q} {v:.4g}"
                             for q, (v, r) in res["quantities"].items())
            print(f"[{name}] {run_name}: cpu {res['cpu_s']:.2f} s; {line}", flush=True)
        if hasattr(case, "finalize"):
            # A case may set references that need all its runs (e.g. a Richardson
            # extrapolation for a convergence study without theory).
            case.finalize(records)
            for r in records:
                r["error"] = r["value"] - r["reference"]
                r["rel_error"] = (r["error"] / abs(r["reference"]) if r["reference"] != 0
                                  else r["error"])
        checks, orders = check_case(case, records)
        if hasattr(case, "plot") and not a.no_plots:
            case.plot(out, records)  # the case's own charts, <case>_*.png
        for o in orders:
            print(f"[{name}] {'fitted order' if o.get('fitted') else 'order'} of {o['quantity']} "
              f"({o['series']}) {o['from']} -> {o['to']}: "
                  f"{o['order']:.3f}" + (f" (min {o['min_order']})" if o.get("min_order") else ""))
        if not all(checks):
            failed = True
        all_records += records
        all_orders += [dict(o, case=name) for o in orders]
        summary.append((name, tier_name, "pass" if all(checks) else "FAIL"))

    out.mkdir(parents=True, exist_ok=True)
    results = [{k: r[k] for k in ("case", "run", "quantity", "value", "reference", "rel_error",
                                  "tolerance", "pass", "known_failure", "gate", "gate_pass", "cpu_s",
                                  "wall_s", "h", "tets", "cycles", "series", "tol_kind",
                                  "reference_note")}
               for r in all_records]
    with open(out / "results.json", "w") as f:
        json.dump({"tier": tier_name, "threads": a.threads, "source": source, "records": results,
                   "orders": all_orders}, f, indent=1, default=r3dverif.json_default)
    r3dverif.write_report(out / "REPORT.md", tier_name, a.threads, all_records, all_orders,
                          None if a.report_only else time.time() - t_start, source)
    if not a.no_plots:
        r3dverif.plot_error_vs_cost(out, all_records)
        r3dverif.plot_quantities(out, all_records)
    if a.compare_with:
        if not compare_results(Path(a.compare_with) / "results.json", results, a.threads,
                               out / "REPORT.md"):
            failed = True
    for s in summary:
        print(f"[{s[0]}] {s[1]}: {s[2]}")
    print(f"run_matrix: {'FAIL' if failed else 'pass'}; report in {out / 'REPORT.md'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
