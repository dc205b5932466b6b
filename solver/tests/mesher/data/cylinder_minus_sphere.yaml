# A cylinder with a spherical bite out of one end (scene 76 of the random CSG study, mesher
# README): the bite's rim is a concave edge. Without the collapse's test that no boundary edge
# ends up on more than two boundary faces, the optimiser's collapses there made 2 such edges
# (b's boundary fan and a's meeting along an edge); the unoptimised mesh has none.
mesh:
  target_tets: 11598
  seed: 4
bodies:
  - name: bitten
    region: 1
    shape: {difference: [{cylinder: {a: [0.8269, 0.1422, 0.7737], b: [0.3253, 0.7021, 0.4506],
                                     radius: 0.1578}},
                         {sphere: {center: [0.7777, 0.2819, 0.7314], radius: 0.1651}}]}
