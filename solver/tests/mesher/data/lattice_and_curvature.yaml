# The close-packed lattices need a uniform size: with curvature sizing they are refused.
mesh:
  size: 0.1
  curvature: {fraction: 0.5}
  advanced:
    lattice: a15
bodies:
  - name: bar
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
