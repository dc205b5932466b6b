# Solid cylinder R = 1 m, L = 5 m at about 500k tets (issue 7's anchor table).
#   reactor3d mesh benchmarks/scenes/cylinder_500k.yaml -o cylinder_500k.msh
mesh:
  target_tets: 524000   # BCC estimate; lands at about 500000 tets after the boundary gap
  seed: 1
  # Smooth every node, not only those of tets below Q 0.9 (solver/src/mesher/README.md: on this
  # cylinder it raises the mean and the worst dihedral; on the reactor scene it lowers Q min);
  # the A15 interior lattice (README, "The close-packed interior lattices"); two rings of the
  # structured cylinder shell at the surface's node count 2 pi R / a (a = 0.071 m), which lift
  # the rim's tets (Q min 0.742 without), with r0_ratio 0.92; the max-min gradient ascent on
  # every ball whose worst tet is below 0.78, not 0.75.
  advanced: {smooth_below: 1.0, lattice: a15, shell_rings: [88, 88], r0_ratio: 0.92,
             gradient_below: 0.78}
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 5], radius: 1.0}}
