# A copper plate in uniaxial strain on the rigid wall at 500 m/s: the centre-of-mass frame of a
# symmetric Cu-on-Cu impact at 1000 m/s (strength off), to 1.5 L/Us, after the shock has
# reflected from the free face. Run: build/bin/r3d-axisym verification/axisym/examples/cu_plate.yaml --nodes n.csv --cells c.csv
plate: {L0: 0.010, velocity: 500, cells: 2000}
end_time: 3.2e-6
courant: 0.2
material:
  rho0: 8930
  eos: {type: mie_gruneisen, C0: 3940, S1: 1.489, gamma0: 2.02, b: 0.47}
