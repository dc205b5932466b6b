# A sphere intersected with a cylinder (scene 129 of the random CSG study, mesher README):
# their intersection curve is a sharp rim. Before the optimiser's boundary-face test its moves
# folded the boundary there (9 pairs of boundary faces intersecting each other); the
# unoptimised mesh has none.
mesh:
  target_tets: 3067
  seed: 4
bodies:
  - name: lens
    region: 1
    shape: {intersection: [{sphere: {center: [0.1369, 0.8299, 0.6558], radius: 0.2497}},
                           {cylinder: {a: [0.3635, 0.7560, 0.1895], b: [0.5388, 0.2093, 0.7300],
                                       radius: 0.2415}}]}
