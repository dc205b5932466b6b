# A ring count that is not a whole number: refused, naming the field.
mesh:
  size: 0.2
  advanced: {shell_rings: [16, 10.5]}
bodies:
  - name: bar
    region: 1
    shape: {cylinder: {a: [0, 0, 0], b: [0, 0, 2], radius: 0.5}}
