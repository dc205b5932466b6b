# Solid cylinder R = 1 m, L = 5 m at about 5k tets (issue 7's anchor table).
#   reactor3d mesh benchmarks/scenes/cylinder_5k.yaml -o cylinder_5k.msh
mesh:
  target_tets: 6100   # BCC estimate; lands at about 5000 tets after the boundary gap
  seed: 1
  # Smooth every node, not only those of tets below Q 0.9 (solver/src/mesher/README.md: on this
  # cylinder it raises the mean and the worst dihedral; on the reactor scene it lowers Q min);
  # the A15 interior lattice (README, "The close-packed interior lattices").
  advanced: {smooth_below: 1.0, lattice: a15}
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 5], radius: 1.0}}
