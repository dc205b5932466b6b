# Bad input: a negative step count for the global mean polish.
mesh:
  size: 0.3
  advanced: {mean_polish: -5}
bodies:
  - name: cylinder
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
