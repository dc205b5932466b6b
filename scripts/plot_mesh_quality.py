#!/usr/bin/env python3
"""plot_mesh_quality.py [--png OUT.png] [--table OUT.md] [--title T] REPORT.json ...

Mesh-quality histograms in the style of the REACTOR3D paper (figs. 3, 5): the radius ratio
Q = 3 r_in / R_circ on the x axis from best (1) to worst (0), the number of elements per bin
(0.05 wide) on the y axis, one curve per report. The reports are the JSON objects of
`reactor3d mesh quality MESH --json` (optionally with "name" and "seconds" added).

    reactor3d mesh quality a.msh --json > a.json
    scripts/plot_mesh_quality.py --png hist.png --table table.md a.json b.json
"""
import argparse
import json
import os
import sys


def load(path):
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f'{path}: cannot read a quality report: {e}')
    for key in ('tets', 'nodes', 'q_mean', 'q_min', 'histogram_best_first'):
        if key not in d:
            sys.exit(f'{path}: not a quality report (missing field {key!r})')
    d.setdefault('name', os.path.splitext(os.path.basename(path))[0])
    return d


def table(reports):
    rows = ['| mesh | tets | nodes | Q mean | Q min | Q p01 | Q<0.3 | Q<0.5 | min dihedral (deg) '
            '| volume (m^3) | wall time (s) |',
            '|---|---|---|---|---|---|---|---|---|---|---|']
    for d in reports:
        t = d.get('seconds')
        rows.append('| {name} | {tets} | {nodes} | {q_mean:.4f} | {q_min:.3f} | {q_p01:.3f} | '
                    '{frac_below_0_3:.2g} | {frac_below_0_5:.2g} | {min_dihedral_deg:.1f} | '
                    '{volume:.4f} | {t} |'.format(t='' if t is None else f'{t:.2f}', **d))
    return '\n'.join(rows) + '\n'


def plot(reports, path, title):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d in reports:
        h = d['histogram_best_first']
        centres = [1 - 0.05 * (i + 0.5) for i in range(len(h))]
        ax.plot(centres, h, marker='o', ms=3,
                label=f"{d['name']}: mean {d['q_mean']:.4f}, min {d['q_min']:.3f}")
    ax.set_xlim(1.0, 0.0)  # best to worst, as in the paper
    ax.set_xlabel('radius ratio Q = 3 r_in / R_circ (best → worst)')
    ax.set_ylabel('tetrahedra per 0.05 bin')
    ax.set_yscale('log')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('reports', nargs='+')
    p.add_argument('--png')
    p.add_argument('--table')
    p.add_argument('--title', default='Mesh quality (radius ratio)')
    a = p.parse_args()
    reports = [load(r) for r in a.reports]
    if a.table:
        with open(a.table, 'w') as f:
            f.write(table(reports))
    else:
        sys.stdout.write(table(reports))
    if a.png:
        plot(reports, a.png, a.title)


if __name__ == '__main__':
    main()
