# The close-packed lattices are laid at one spacing: with a graded size they are refused.
mesh:
  size: 0.1
  grading: {h_max: 0.2, rate: 0.5}
  advanced:
    lattice: a15
bodies:
  - name: bar
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
