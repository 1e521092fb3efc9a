# E1 (paper 2.1.3): the mixing layer with one constrained fluid. The lower
# fluid is a grid of masses linked by linear visco-elastic springs (A.1); the
# upper fluid, free particles in thresholded viscous interaction (A.3), moves
# past it. Between the two fluids: thresholded viscous (this file) or linear
# viscous (the `linear` variant of config/config.yaml: dampers made at t = 0
# between the masses closer than dv0). The paper: linear, no curls;
# thresholded, curls, heaps, fractures and dissipation.
#
# Choices where the paper is silent (each with its reason):
# - box 2.4 m x 1.0 m periodic in x (an endless layer), open in y;
# - both fluids on a 3 cm square lattice (80 x 8 masses each): below dv0, so
#   that the first rows of the two fluids start in viscous contact;
# - grid springs k = 1 N/m, z = 0.05 N*s/m between nearest neighbours (within
#   3.1 cm): soft enough to deform (K' = 1.8e-05), damped lightly;
# - the grid moves at -0.2 m/s and the free fluid at +0.2 m/s (Delta U =
#   0.4 m/s), the free fluid with 2 mm jitter.
name: e1_mixing_layer
description: a spring-lattice fluid and a free viscous fluid sliding past each other
dimension: 2
time_step: 1/1050 s
duration: 8 s
output_interval: 0.05 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [2.4 m, 1.0 m]
  periodic: [true, false]
groups:
  grid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.015 m, 0.265 m], upper: [2.4 m, 0.5 m], spacing: 3 cm}
    velocity: [-0.2 m/s, 0 m/s]
  flow:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.015 m, 0.505 m], upper: [2.4 m, 0.74 m], spacing: 3 cm,
            jitter: 2 mm}
    velocity: [0.2 m/s, 0 m/s]
interactions:
  springs:                    # A.1: the grid's nearest neighbours, rest length = initial distance
    type: linear
    between: [[grid, grid]]
    within: 3.1 cm
    k: 1 N/m
    z: 0.05 N*s/m
  flow_viscous:               # A.3 within the free fluid
    type: viscous
    between: [[flow, flow]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  mixing:                     # A.3 between the fluids (the variant under test)
    type: viscous
    between: [[grid, flow]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
