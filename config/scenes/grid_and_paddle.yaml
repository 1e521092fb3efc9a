# The ingredients of the paper's first experiment (2.1.3) in one small scene:
# a "solid" fluid made of a lattice of masses joined by linear visco-elastic
# springs (A.1) and held by springs to fixed anchor masses, a free fluid
# flowing past it in thresholded viscous contact (A.3), and a driven paddle
# (visco-elastic buffer, A.4) swinging through the free fluid.
name: grid_and_paddle
description: spring lattice anchored to fixed masses, a free fluid, a driven paddle
dimension: 2
time_step: 1/1050 s
duration: 1 s
output_interval: 0.05 s
seed: 3
box:
  lower: [0 m, 0 m]
  upper: [1.2 m, 0.6 m]
  periodic: [true, false]
groups:
  grid:                          # the constrained fluid: a spring lattice
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02, 0.05], upper: [1.18, 0.2], spacing: 4 cm}
  anchors:                       # fixed points the lattice hangs from
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.02, 0.01], upper: [1.18, 0.01], spacing: 4 cm}
  flow:                          # the free fluid moving past the lattice
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02, 0.23], upper: [1.18, 0.4], spacing: 3 cm, jitter: 2 mm}
    velocity: [0.3 m/s, 0 m/s]
  paddle:                        # an obstacle moved along a prescribed path
    mass: 1 kg
    motion: driven
    place: {type: ring, center: [0.6 m, 0.48 m], radius: 3 cm, count: 8}
    path: {type: oscillation, amplitude: [0.2 m, 0 m], frequency: 0.5 Hz}
interactions:
  lattice_springs:               # A.1 between lattice neighbours (rest length: initial)
    type: linear
    between: [[grid, grid]]
    within: 4.1 cm
    k: 5 N/m
    z: 0.05 N*s/m
    d0: auto
  hangers:                       # A.1 from the bottom row to its anchors
    type: linear
    between: [[grid, anchors]]
    within: 4.1 cm
    k: 5 N/m
    z: 0.05 N*s/m
  pressure:                      # A.2 among the free fluid
    type: buffer
    between: [[flow, flow]]
    k: 0.15 N/m
    de0: 9 cm
  mixing:                        # A.3: thresholded viscosity within and between the fluids
    type: viscous
    between: [[flow, flow], [flow, grid]]
    z: 5 N*s/m
    dv0: 3.5 cm
  obstacle:                      # A.4: the paddle pushes the fluid and feels it back
    type: visco_elastic_buffer
    between: [[paddle, flow]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
