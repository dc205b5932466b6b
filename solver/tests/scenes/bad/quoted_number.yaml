end_time: 1.0e-5
materials:
  Al:
    rho0: 2700
    eos: {type: linear, K: 7.6e10}
    strength: {type: elastic, G: 2.6e10}
bodies:
  - material: Al
    box: {size: [0.01, '0.01', 0.01], cells: [1, 1, 1]}
