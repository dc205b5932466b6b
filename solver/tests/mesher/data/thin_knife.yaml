# A box 0.025 m thin cut by a sphere (scene 207 of the random CSG study, mesher README): the
# sphere meets the box face at a 33-degree rim, where the Delaunay stage and the peeling leave
# no edge between 11 of the 38 pairs of neighbouring rim nodes. Without the optimiser's test
# that a curve node does not pass another node of its curve, its gradient steps slid rim nodes
# past each other there (21 pairs of boundary faces intersecting); the unoptimised mesh has none.
mesh:
  target_tets: 7157
  seed: 4
bodies:
  - name: thin_knife
    region: 1
    shape: {intersection: [{box: {min: [0.4267, 0.1109, 0.0800], max: [0.4515, 0.4495, 0.5579]}},
                           {sphere: {center: [0.2030, 0.1526, 0.5559], radius: 0.2651}}]}
