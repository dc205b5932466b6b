# The union of two cones (scene 6 of the random CSG study, mesher README): where they join, a
# concave edge. The Delaunay triangulation of the settled nodes does not hold the surface
# triangulation there: cells kept for their interior nodes reach across the outside wedge
# (2 boundary edges of four faces, 1 face off the surface), which the boundary repair removes.
mesh:
  target_tets: 5150
  seed: 5
bodies:
  - name: cones
    region: 1
    shape: {union: [{cone: {a: [0.7098, 0.1295, 0.2165], b: [0.5692, 0.8724, 0.6879],
                            radius_a: 0.1798, radius_b: 0.0044}},
                    {cone: {a: [0.7415, 0.6839, 0.4312], b: [0.5306, 0.6456, 0.2544],
                            radius_a: 0.2384, radius_b: 0.1610}}]}
