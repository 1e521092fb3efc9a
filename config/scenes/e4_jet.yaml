# E4, second part (paper 3, figure 8): a jet shot into a medium of scattered
# particles, with the full model of E3 (buffer pressure and thresholded
# viscosity between all particles, loose walls). The paper: Von Karman
# profiles with inverted Kelvin-Helmholtz eddies along the jet.
#
# Choices where the paper is silent (each with its reason):
# - channel 3.0 m x 1.2 m, periodic in x, walls at y = 0 and 1.2 m as in E3;
# - the medium: 2,000 particles placed at random (the paper's "scattered
#   particles"; about 1,630 outside the jet's strip), at rest, a little below
#   the density of E3's lattice;
# - the jet: a strip 1.2 m long and 0.2 m wide on a 4 cm lattice in the middle
#   of the channel, shot at 0.8 m/s (a speed at which the jet crosses the box
#   in about 4 s, the run's length); it is not refilled (no source yet), so it
#   is a slug of fluid rather than a steady jet.
name: e4_jet
description: a jet of particles shot into a medium of scattered particles
dimension: 2
time_step: 1/1050 s
duration: 8 s
output_interval: 0.05 s
seed: 1
box:
  lower: [0 m, -0.1 m]
  upper: [3.0 m, 1.3 m]
  periodic: [true, false]
groups:
  jet:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.5 m], upper: [1.2 m, 0.7 m], spacing: 4 cm,
            jitter: 2 mm}
    velocity: [0.8 m/s, 0 m/s]
  medium:
    mass: 0.05 kg
    place: {type: random, lower: [0 m, 0.06 m], upper: [3.0 m, 1.14 m], count: 2000,
            holes: [{type: box, lower: [0 m, 0.48 m], upper: [1.22 m, 0.72 m]}]}
  floor:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 0 m], upper: [3.0 m, 0 m], spacing: 2 cm}
  ceiling:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 1.2 m], upper: [3.0 m, 1.2 m], spacing: 2 cm}
interactions:
  pressure:
    type: buffer
    between: [[jet, jet], [jet, medium], [medium, medium]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:
    type: viscous
    between: [[jet, jet], [jet, medium], [medium, medium]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  confinement:
    type: visco_elastic_buffer
    between: [[jet, floor], [jet, ceiling], [medium, floor], [medium, ceiling]]
    k: 0.5 N/m
    de0: 6 cm
    z: 0.5 N*s/m
    dv0: 6 cm
