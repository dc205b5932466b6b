# Bad input: a lattice shift of a whole cell (each fraction must lie in [0, 1)).
mesh:
  size: 0.3
  advanced:
    lattice_shift: [0.5, 1.0, 0]
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
