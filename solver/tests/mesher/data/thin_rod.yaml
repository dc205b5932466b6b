# A rod about two tets across (h = 0.045 m at r = 0.05 m): test Mesher.ARodTwoTetsAcrossHasAManifoldBoundary.
mesh: {target_tets: 12000, seed: 1}
bodies:
  - {name: rod, region: 1, shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 6], radius: 0.05}}}
