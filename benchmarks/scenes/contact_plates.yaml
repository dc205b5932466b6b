# Contact speed scene (issue 4/5): reactor3d run benchmarks/scenes/contact_plates.yaml -o out/plates --threads 2
# Two copper plates (60 x 60 x 4 hexes of 1 mm, 6 tets each: 172 800 tets, 16 k surface nodes),
# the upper one striking the lower at 100 m/s across a 10 um gap: contact from cycle ~2, no failure.
end_time: 1.0e-3
max_cycles: 200
courant: 0.6
output:
  interval: 1.0e-3
  energy_every: 50
materials:
  Cu: {file: Cu, eos: mie_gruneisen, strength: johnson_cook}
bodies:
  - name: lower
    material: Cu
    box: {origin: [0, 0, 0], size: [0.06, 0.06, 0.004], cells: [60, 60, 4]}
  - name: upper
    material: Cu
    box: {origin: [0.005, 0, 0.00401], size: [0.06, 0.06, 0.004], cells: [60, 60, 4]}
    velocity: [0, 0, -100]
contact: {self: false}
