# Bad input: an interior lattice the mesher does not know (bcc, a15, c15).
mesh:
  size: 0.3
  advanced:
    lattice: fcc
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
