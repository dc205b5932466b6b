# thickness.min at or above the mesh size refines nothing: refused, naming the field and value.
mesh:
  size: 0.1
  thickness: {across: 3, min: 0.2}
bodies:
  - {name: plate, region: 1, shape: {box: {min: [0, 0, 0], max: [1, 1, 0.05]}}}
