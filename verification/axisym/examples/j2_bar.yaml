# The 227 m/s J2 copper bar (Wilkins-Guinan/Simo benchmark) in r3d-axisym: 4 cells across the
# radius for a quick look (about 1 s); the verification matrix runs 8, 16 and 32
# (cases/taylor_j2_227/axisym.yaml.in). Run: build/bin/r3d-axisym verification/axisym/examples/j2_bar.yaml
bar: {R0: 0.0032, L0: 0.0324, velocity: 227, cells_radial: 4}
end_time: 8.0e-5
material:
  rho0: 8930
  eos: {type: linear, K: 1.3e11}
  strength: {G: 4.3333333333e10, A: 4.0e8, B: 1.0e8, n: 1, C: 0}
