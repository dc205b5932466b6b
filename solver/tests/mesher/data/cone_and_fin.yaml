# A cone joined to a box 0.055 m thin (scene 128 of the random CSG study, mesher README): the
# Delaunay stage leaves a boundary edge of four faces and a face off the surface where they join;
# dropping interior nodes does not remove them, a boundary node added at each does.
mesh:
  target_tets: 3512
  seed: 4
bodies:
  - name: cone_and_fin
    region: 1
    shape: {union: [{cone: {a: [0.5092, 0.2072, 0.1230], b: [0.2234, 0.6104, 0.3013],
                            radius_a: 0.2670, radius_b: 0.1426}},
                    {box: {min: [0.1502, 0.3879, 0.0148], max: [0.6545, 0.6370, 0.0701]}}]}
