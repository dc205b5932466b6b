#!/usr/bin/env bash
# run.sh [BUILD_DIR] [SIZES]: meshes the cylinder R = 1 m, L = 5 m with gmsh 4.8 (Delaunay + its
# optimiser), TetGen 1.5 (-pq1.2 -O9/7 -o/130), netgen 6.2 (10 optimisation steps; not at 500k) and
# Reactor3D at about the same tet counts, runs
# `reactor3d mesh improve` (with and without --lattice a15) on the other generators' meshes (up to 50k), and writes one JSON quality report
# per mesh (with the wall time) into results/, then results/table.md and results/histogram.png.
#   benchmarks/mesh_compare/run.sh build "5k 50k 500k"
# Needs the Debian packages gmsh, tetgen and python3-netgen (scripts/setup.sh installs them).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
sizes=${2:-"5k 50k 500k"}
r3d=$build/bin/reactor3d
py=/usr/bin/python3
out=$here/results
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

now() { date +%s.%N; }
# report NAME MESH SECONDS: quality JSON with the generator's wall time added.
report() {
    "$r3d" mesh quality "$2" --json | "$py" -c '
import json, sys
d = json.load(sys.stdin); d["name"] = sys.argv[1]; d["seconds"] = float(sys.argv[2])
json.dump(d, open(sys.argv[3], "w"))' "$1" "$3" "$out/$1.json"
    echo "  $1: $(cut -c1-120 "$out/$1.json")"
}

declare -A tets=([5k]=5000 [50k]=50000 [500k]=500000)
for s in $sizes; do
    n=${tets[$s]}
    # gmsh's tet count at size h is ~3018 (0.3 / h)^3 for this cylinder (measured).
    h=$("$py" -c "print(0.3 * (3018 / $n) ** (1 / 3))")
    echo "== $s tets (gmsh/TetGen size h = $h m)"
    t0=$(now)
    gmsh -3 -setnumber h "$h" -format msh41 "$here/cylinder.geo" -o "$work/gmsh_$s.msh" >/dev/null
    report "gmsh_$s" "$work/gmsh_$s.msh" "$("$py" -c "print($(now) - $t0)")"

    # TetGen on gmsh's surface triangulation at the same h; -a 1.8 h^3 lands near the target count.
    gmsh -2 -setnumber h "$h" -save_all -format stl "$here/cylinder.geo" -o "$work/surf_$s.stl" \
        >/dev/null
    a=$("$py" -c "print(1.8 * $h ** 3)")
    t0=$(now)
    (cd "$work" && tetgen -pq1.2 -O9/7 -o/130 -a"$a" -Q "surf_$s.stl")
    dt=$("$py" -c "print($(now) - $t0)")
    "$py" "$here/tetgen_to_msh.py" "$work/surf_$s.1" "$work/tetgen_$s.msh"
    report "tetgen_$s" "$work/tetgen_$s.msh" "$dt"

    # netgen 6.2: tets ~ 1948 (0.3 / h)^3 for this cylinder (measured); not run at 500k (minutes).
    gens="gmsh tetgen"
    if [ "$s" != 500k ] && "$py" -c "import netgen.csg" 2>/dev/null; then
        hn=$("$py" -c "print(0.3 * (1948 / $n) ** (1 / 3))")
        t0=$(now)
        "$py" "$here/netgen_cylinder.py" "$hn" "$work/netgen_$s.msh" >/dev/null 2>&1
        report "netgen_$s" "$work/netgen_$s.msh" "$("$py" -c "print($(now) - $t0)")"
        gens="gmsh tetgen netgen"
    fi

    t0=$(now)
    "$r3d" mesh "$root/benchmarks/scenes/cylinder_$s.yaml" -o "$work/reactor3d_$s.msh" >/dev/null
    report "reactor3d_$s" "$work/reactor3d_$s.msh" "$("$py" -c "print($(now) - $t0)")"

    [ "$s" = 500k ] && continue # improve at 500k: ~5 min on the shared machine (four candidates)
    for g in $gens; do
        t0=$(now)
        "$r3d" mesh improve "$work/${g}_$s.msh" -o "$work/${g}_${s}_improved.msh" >/dev/null
        report "${g}_${s}_improved" "$work/${g}_${s}_improved.msh" \
            "$("$py" -c "print($(now) - $t0)")"
        # ... with the A15 interior lattice in the re-triangulated candidates (--lattice a15)
        t0=$(now)
        "$r3d" mesh improve "$work/${g}_$s.msh" -o "$work/${g}_${s}_improved_a15.msh" \
            --lattice a15 >/dev/null
        report "${g}_${s}_improved_a15" "$work/${g}_${s}_improved_a15.msh" \
            "$("$py" -c "print($(now) - $t0)")"
    done
done
"$py" "$root/scripts/plot_mesh_quality.py" --table "$out/table.md" "$out"/*.json
"$py" "$root/scripts/plot_mesh_quality.py" --table /dev/null --png "$out/histogram.png" \
    --title "Cylinder R = 1 m, L = 5 m at ~50k tets: radius ratio" "$out"/*_50k*.json
echo "wrote $out/table.md and $out/histogram.png"
