# Solid cylinder R = 1 m, L = 5 m at about 50k tets (issue 7's anchor table).
#   reactor3d mesh benchmarks/scenes/cylinder_50k.yaml -o cylinder_50k.msh
mesh:
  target_tets: 54600   # BCC estimate; lands at about 50000 tets after the boundary gap
  seed: 1
  # Smooth every node, not only those of tets below Q 0.9 (solver/src/mesher/README.md: on this
  # cylinder it raises the mean and the worst dihedral; on the reactor scene it lowers Q min);
  # the A15 interior lattice (README, "The close-packed interior lattices"); the max-min
  # gradient ascent on every ball whose worst tet is below 0.78, not 0.75 (lifts Q min from
  # 0.749956 to 0.750162); then 50 steps of the global mean polish (README, "The global mean
  # polish").
  advanced: {smooth_below: 1.0, lattice: a15, gradient_below: 0.78, mean_polish: 50}
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 5], radius: 1.0}}
