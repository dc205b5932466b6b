# A 0.6 x 0.6 m plate 0.06 m thick at h = 0.1 m: uniform, the size is refused (larger than half
# the plate's thickness); with `thickness: {across: 2}` the plate gets h = 0.03 m (two spacings
# across) and the size grows back to 0.1 at 0.3 per metre away from it.
mesh:
  size: 0.1
  seed: 1
  thickness: {across: 2}
bodies:
  - {name: plate, region: 1, shape: {box: {min: [0, 0, 0], max: [0.6, 0.6, 0.06]}}}
