# E3, shock propagation (paper 2.2.2): the fluid of E3 (buffer pressure and
# thresholded viscosity between all particles) at rest in a channel, struck
# by a piston. With pressure the paper expects a compression front that
# travels ahead of the piston; the variants of config/config.yaml remove the
# pressure or the viscosity.
#
# Choices where the paper is silent (each with its reason):
# - channel 3.0 m x 0.6 m, periodic in y (no side walls: the front is plane),
#   closed at x = 3 m by a fixed column of wall masses;
# - fluid on a 4 cm square lattice as in E3 (75 x 15 = 1,125 masses);
# - the piston: a column of masses driven at 0.3 m/s from x = 0 (half the
#   speed of E3's flow), in A.4 contact with the fluid as E3's obstacle.
name: e3_shock
description: a piston driven into E3's pressurised fluid launches a compression front
dimension: 2
time_step: 1/1050 s
duration: 4 s
output_interval: 0.05 s
seed: 1
box:
  lower: [-0.1 m, 0 m]
  upper: [3.1 m, 0.6 m]
  periodic: [false, true]
groups:
  fluid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.06 m, 0.02 m], upper: [2.96 m, 0.6 m], spacing: 4 cm,
            jitter: 2 mm}
  piston:
    mass: 1 kg
    motion: driven
    place: {type: lattice, lower: [0 m, 0.01 m], upper: [0 m, 0.6 m], spacing: 2 cm}
    path: {type: line, velocity: [0.3 m/s, 0 m/s]}
  wall:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [3.02 m, 0.01 m], upper: [3.02 m, 0.6 m], spacing: 2 cm}
interactions:
  pressure:
    type: buffer
    between: [[fluid, fluid]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:
    type: viscous
    between: [[fluid, fluid]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  contact:                    # A.4 between the fluid and the piston and wall, as E3's obstacle
    type: visco_elastic_buffer
    between: [[fluid, piston], [fluid, wall]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
