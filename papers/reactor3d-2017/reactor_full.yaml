# The model reactor (TOPAZ-II-class, README.md) striking a rigid surface at 200 m/s, bottom first,
# run to 685 us as in the paper (REACTOR3D 2017, section 5). The paper's resolution: about 1.5e6 cells,
# UO2 fuel rods in steel cladding (region 3).
end_time: 6.85e-4
# The cost configuration (README.md "The full run at Courant 0.9"): Courant 0.9 (the demo and
# medium scenes keep 0.6; the stability case is stable to 1.7 with this step rule), soft contact
# (below) and selective mass scaling. For the runs of the resolution study set courant: 0.6,
# delete the mass_scaling line (or set time_step: 1.5e-7 at 0.6, the same elements) and soft.
courant: 0.9
# Selective mass scaling (solver/README.md "Mass scaling"): the few per cent of the elements whose
# stable step courant h / c_L is below 2.25e-7 s (1.5e-7 s at Courant 0.6: the 2 mm reflector web
# outside the drum bores, the edges of the B4C sectors and of the covers) get the inertia for that
# step; README.md "Full resolution with mass scaling" has what it adds and changes.
mass_scaling: {time_step: 2.25e-7, max_added_mass: 0.005}
output:
  interval: 2.5e-5          # 28 frames; frames at t = 0 and at the end always
  energy_every: 20
  checkpoint_interval: 1.0e-4
materials:
  # Strength and failure: each parameter's source is in its eos_lab material file.
  Be:
    file: Be
    eos: mie_gruneisen
    strength: perfectly_plastic                     # Steinberg 1996 G0, Y0
    failure: {spall: file, plastic_strain: 0.1, distortion: true}
  ZrH:
    file: ZrH
    eos: mie_gruneisen
    strength: elastic
    failure: {principal_stress: file, distortion: true}   # brittle hydride
  UO2:
    file: UO2
    eos: mie_gruneisen
    strength: elastic
    failure: {principal_stress: file, distortion: true}   # brittle ceramic fuel
  Steel:
    file: SS304
    eos: mie_gruneisen
    strength: perfectly_plastic                     # Steinberg 1996 G0, Y0
    failure: {spall: file, plastic_strain: 0.5, distortion: true}
  B4C:
    file: B4C
    eos: mie_gruneisen
    strength: perfectly_plastic
    failure: {principal_stress: file, distortion: true}
bodies:
  - name: reactor
    geometry: reactor_full.geom.yaml
    materials: {1: ZrH, 2: UO2, 3: Steel, 5: Be, 6: Be, 7: B4C, 8: Be, 9: Be}
    velocity: [0, 0, -200]
    formulation: nodal_pressure
walls:
  - {point: [0, 0, -1.0e-4], normal: [0, 0, 1]}   # the hard surface, 0.1 mm below the object
particles: {stiffness: 2.0e8, restitution: 0.5, friction: 0.3}   # k ~ E r / 10; the soft law (default) caps light pairs at m* (0.2/dt)^2, so the DEM law does not bound the step
contact: {self: true, soft: true}   # pieces that break apart keep colliding; soft: no pair lowers the step
