# A rod 1.5 sizes in radius (random CSG scene 589 of scripts/random_csg_study.py): peeling once
# opened a pocket under a flat tet of four lateral nodes, whose roof faced in, and the optimiser
# folded it over the surface (test_mesher.cpp, PeelingOpensNoPocketUnderAFlatTet).
mesh:
  target_tets: 2063
  seed: 3
bodies:
  - name: b
    region: 1
    shape: {cylinder: {a: [0.2810, 0.8538, 0.6023], b: [0.4089, 0.2705, 0.6193], radius: 0.0351}}
