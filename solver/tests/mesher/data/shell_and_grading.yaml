# The structured shell needs a uniform size: with grading it is refused.
mesh:
  size: 0.1
  grading: {h_max: 0.2, rate: 0.5}
  advanced: {shell_rings: [16, 16]}
bodies:
  - name: bar
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
