# A cylinder cut by a plane leaning 33 degrees from its axis: along the cut the edge's wedge
# runs from 147 degrees (x = 0.5) to 33 (x = -0.5). Before the optimiser's boundary-face test
# (mesher README, "Boundary faces the optimiser keeps on the surface") its moves left two faces
# across the edge at x = 0, off the surface; the unoptimised mesh has none.
mesh:
  size: 0.08
  seed: 1
bodies:
  - name: knife
    region: 1
    shape: {intersection: [{cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}},
                           {half_space: {point: [0, 0, 1], normal: [0.8386706, 0, -0.5446390]}}]}
