#!/usr/bin/python3
"""Final shape of a Taylor-bar run against a Johnson & Cook (1983) test.

    scripts/plot_taylor.py out/demo/taylor_bar/results.h5 --velocity 146 -o out/demo/taylor_bar.png

Prints the final length Lf, footprint diameter Df and bulge diameter W (0.2 L0 above the impact
face) with the test's values and the errors, and plots the outer profile (largest node radius in
bins along the axis) of the first and last frames over the test's digitized profile when the
reference has one (130 and 146 m/s), with that profile's RMS and largest error. The measures are
the verification matrix's (verification/r3dverif.py: taylor_measure, taylor_profile_errors), so
they match the taylor_cu case's. Reads data/reference/taylor/.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "verification"))
import r3dverif  # noqa: E402  (the matrix's Taylor measures: Lf, Df, W, the profile norms)

REF = ROOT / "data" / "reference" / "taylor"


def profile(x, bins=40):
    """The outer profile for the picture: the largest node radius in `bins` bins along the axis."""
    z = x[:, 2] - x[:, 2].min()
    axis = x[:, :2].mean(axis=0)
    r = np.hypot(x[:, 0] - axis[0], x[:, 1] - axis[1])
    edges = np.linspace(0.0, z.max(), bins + 1)
    k = np.clip(np.digitize(z, edges) - 1, 0, bins - 1)
    rmax = np.array([r[k == i].max() if np.any(k == i) else np.nan for i in range(bins)])
    return 0.5 * (edges[1:] + edges[:-1]), rmax


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", help="results.h5 of the run (energy.jsonl beside it)")
    ap.add_argument("--velocity", type=float, required=True,
                    help="impact speed, m/s (selects the test)")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    a = ap.parse_args()
    results = Path(a.results)
    for need in (results, results.parent / "energy.jsonl"):
        if not need.exists():
            sys.exit(f"plot_taylor: {need} not found")
    try:
        ref = r3dverif.taylor_reference(REF / "cu_ofhc_johnson_cook_1983.csv", a.velocity,
                                        ("D0_mm", "Lf_mm", "Df_mm", "W_mm"))
    except r3dverif.RunError as e:
        sys.exit(f"plot_taylor: no Johnson & Cook (1983) test at {a.velocity:g} m/s ({e})")
    _, frames = r3dverif.read_frames(results)
    x0, x1, t1 = frames[0]["position"], frames[-1]["position"], frames[-1]["time"]
    L0 = x0[:, 2].max() - x0[:, 2].min()
    R0 = 0.5e-3 * ref["D0_mm"]
    m = r3dverif.taylor_measure(results.parent, L0, R0)
    print(f"Taylor bar at {a.velocity:g} m/s, t = {t1 * 1e6:.1f} us (Johnson & Cook 1983 test in "
          f"brackets)")
    for name in ("Lf", "Df", "W"):
        v, rv = m[name] * 1e3, ref[name + "_mm"]
        print(f"  {name} = {v:.3f} mm  [{rv:.3f} mm]  error {100 * (v - rv) / rv:+.1f} %")
    prof = REF / "profiles" / f"cu_ofhc_jc1983_{a.velocity:g}ms_profile.dat"
    if prof.exists():
        rms, worst = r3dverif.taylor_profile_errors(m, R0, prof)
        print(f"  profile against the digitized one: RMS {rms:.3f} R0, max {worst:.3f} R0")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 7))
    z0c, r0c = profile(x0)
    zc, rc = profile(x1)
    ax.plot(r0c * 1e3, z0c * 1e3, "k:", label="initial")
    ax.plot(rc * 1e3, zc * 1e3, "b-", label=f"computed, t = {t1 * 1e6:.0f} µs")
    if prof.exists():
        d = np.loadtxt(prof, comments="#")
        d = d[d[:, 0] > 0]
        ax.plot(d[:, 0], d[:, 1], "ro", label="Johnson & Cook 1983 (digitized, Banerjee)")
    ax.axhline(ref["Lf_mm"], color="r", ls="--", lw=0.8, label="test final length")
    ax.set_xlabel("radius, mm")
    ax.set_ylabel("height above the wall, mm")
    ax.set_title(f"OFHC Cu Taylor bar, {a.velocity:g} m/s")
    ax.set_aspect("equal")
    ax.set_xlim(0, max(12.0, m["Df"] * 0.8e3))  # room on the right for the legend
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"plot_taylor: wrote {a.output}")


if __name__ == "__main__":
    main()
