#!/usr/bin/env python3
"""random_csg_study.py [--first N] [--last M] [--reactor3d BIN] [--out DIR] [--no-optimise]

The mesher's random CSG study (solver/src/mesher/README.md, "Boundary faces the optimiser keeps
on the surface"): scene i (seeded by i, so the same i is always the same scene) is a box, a box
0.02-0.1 m thin, a cylinder, a rod of radius 0.01-0.05 m, a sphere or a cone, or the union,
difference or intersection of two, inside the unit cube, with target_tets 800-12 000 and a mesh
seed 1-5. Each scene is written to DIR/sI.yaml and meshed with `reactor3d mesh`; one line per
scene is printed:

    I rc=RC [OFF NONMANIFOLD PAIRS] TETS NODES Q_MEAN Q_MIN optimise T s

(the bracket is empty for a clean mesh: no face off the surface, no boundary edge of more than
two faces, no pair of boundary faces intersecting; rc != 0 is a refused scene). Standard
library only.

    scripts/random_csg_study.py --first 1 --last 200 --reactor3d build/bin/reactor3d
"""
import argparse
import json
import os
import random
import re
import subprocess
import sys


def point(r):
    return "[%.4f, %.4f, %.4f]" % tuple(r.uniform(0.1, 0.9) for _ in range(3))


def primitive(r):
    k = r.choice(['box', 'cyl', 'sph', 'cone', 'thinbox', 'rod'])
    if k in ('box', 'thinbox'):
        a = [r.uniform(0, 0.5) for _ in range(3)]
        b = [x + r.uniform(0.2, 0.6) for x in a]
        if k == 'thinbox':
            i = r.randrange(3)
            b[i] = a[i] + r.uniform(0.02, 0.1)
        return "{box: {min: [%.4f, %.4f, %.4f], max: [%.4f, %.4f, %.4f]}}" % tuple(a + b)
    if k == 'cyl':
        return "{cylinder: {a: %s, b: %s, radius: %.4f}}" % (point(r), point(r), r.uniform(0.1, 0.35))
    if k == 'rod':
        return "{cylinder: {a: %s, b: %s, radius: %.4f}}" % (point(r), point(r), r.uniform(0.01, 0.05))
    if k == 'sph':
        return "{sphere: {center: %s, radius: %.4f}}" % (point(r), r.uniform(0.15, 0.4))
    return "{cone: {a: %s, b: %s, radius_a: %.4f, radius_b: %.4f}}" % (
        point(r), point(r), r.uniform(0.1, 0.35), r.uniform(0, 0.2))


def scene(i, optimise=True, advanced=""):
    r = random.Random(i)
    if r.random() < 0.25:
        shape = primitive(r)
    else:
        op = r.choice(['union', 'difference', 'intersection'])
        shape = "{%s: [%s, %s]}" % (op, primitive(r), primitive(r))
    tets, seed = r.randint(800, 12000), r.randint(1, 5)
    opt = "" if optimise else "  optimise: false\n"
    if advanced:
        opt += "  advanced: {%s}\n" % advanced
    return ("mesh:\n  target_tets: %d\n%s  seed: %d\nbodies:\n  - name: b\n    region: 1\n"
            "    shape: %s\n" % (tets, opt, seed, shape))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[2])
    ap.add_argument('--first', type=int, default=1)
    ap.add_argument('--last', type=int, default=200)
    ap.add_argument('--reactor3d', default='build/bin/reactor3d')
    ap.add_argument('--out', default='random_csg')
    ap.add_argument('--no-optimise', action='store_true', help='mesh with optimise: false')
    ap.add_argument('--advanced', default='',
                    help="fields added to every scene's mesh.advanced, e.g. 'lattice: a15'")
    a = ap.parse_args()
    if not os.access(a.reactor3d, os.X_OK):
        sys.exit("random_csg_study.py: no executable reactor3d at '%s' (--reactor3d)" % a.reactor3d)
    os.makedirs(a.out, exist_ok=True)
    warn = re.compile(r"(\d+) boundary faces off the surface, (\d+) boundary edges of more than "
                      r"two boundary faces, (\d+) pairs")
    for i in range(a.first, a.last + 1):
        path = os.path.join(a.out, "s%d.yaml" % i)
        with open(path, 'w') as f:
            f.write(scene(i, not a.no_optimise, a.advanced))
        msh = os.path.join(a.out, "s%d.msh" % i)
        p = subprocess.run([a.reactor3d, 'mesh', path, '-o', msh, '--json'], capture_output=True,
                           text=True, timeout=600)
        out = p.stdout + p.stderr
        w = warn.search(out)
        defects = " ".join(w.groups()) + " " if w else ""
        line = "%d rc=%d [%s]" % (i, p.returncode, defects)
        if p.returncode == 0:
            q = json.loads(p.stdout.strip().split('\n')[-1])
            t = re.search(r"optimise ([\d.]+) s", out)
            line += " %d %d %.6f %.6f" % (q['tets'], q['nodes'], q['q_mean'], q['q_min'])
            if t:
                line += "  optimise %s s" % t.group(1)
        print(line, flush=True)
        if os.path.exists(msh):
            os.remove(msh)


if __name__ == '__main__':
    main()
