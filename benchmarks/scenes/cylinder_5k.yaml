# Solid cylinder R = 1 m, L = 5 m at about 5k tets (issue 7's anchor table).
#   reactor3d mesh benchmarks/scenes/cylinder_5k.yaml -o cylinder_5k.msh
# The structured cylinder shell (solver/src/mesher/README.md): rings of 16, 16, 11 and 6 nodes,
# each turned half a step from its neighbours (bent BCC (110) layers), in planes a / sqrt(2)
# apart. The axis inside the rings is filled from the A15 interior lattice, moved by
# lattice_shift so that about one node per plane is left there (20 along the axis against 16 from
# BCC), then relaxed by the dynamic method. The optimiser smooths every node (smooth_below 1) and
# polishes balls whose worst tet stays above 0.8; then up to 500 steps of the global mean polish
# with no tet below 0.8 (README, "The global mean polish").
mesh:
  target_tets: 5000  # sets a = 0.335 m; the shell, not the BCC estimate, sets the count (~5.2k)
  seed: 1
  advanced: {shell_rings: [16, 16, 11, 6], shell_depth: 0.96, shell_axial: 1.0, r0_ratio: 0.85,
             lattice: a15, lattice_shift: [0.5833, 0.0833, 0],
             smooth_below: 1.0, polish_mean_above: 0.8, mean_polish: 500, mean_polish_floor: 0.8}
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 5], radius: 1.0}}
