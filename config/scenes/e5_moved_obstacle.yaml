# E5, figure 3 of the paper: an obstacle moved through the fluid. The fluid
# of E3 (buffer pressure and thresholded viscosity) at rest in a channel;
# a ring of masses driven along a straight line (or by a recorded gesture,
# see docs/scenes.md) pushes it through visco-elastic buffers, so the fluid
# pushes back: the drag and lift on the obstacle are stored as
# group_force_x/y (N) and its torque as group_torque (N m).
#
# Choices where the paper is silent (each with its reason):
# - channel 3.0 m x 1.2 m, periodic in x, loose walls at y = 0 and 1.2 m as
#   in E3; fluid on a 4 cm lattice with a hole where the obstacle starts;
# - obstacle: 16 masses on a 10 cm ring (as E3's), moved at 0.4 m/s along x
#   (config/config.yaml varies the speed), for 4 s: 1.6 m, about half the
#   channel, so that it never meets its own wake.
name: e5_moved_obstacle
description: an obstacle driven through E3's fluid at rest; the fluid pushes back
dimension: 2
time_step: 1/1050 s
duration: 4 s
output_interval: 0.02 s
seed: 1
box:
  lower: [0 m, -0.1 m]
  upper: [3.0 m, 1.3 m]
  periodic: [true, false]
groups:
  fluid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.06 m], upper: [3.0 m, 1.14 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: disc, center: [0.6 m, 0.6 m], radius: 16 cm}]}
  floor:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 0 m], upper: [3.0 m, 0 m], spacing: 2 cm}
  ceiling:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 1.2 m], upper: [3.0 m, 1.2 m], spacing: 2 cm}
  obstacle:
    mass: 1 kg
    motion: driven
    place: {type: ring, center: [0.6 m, 0.6 m], radius: 10 cm, count: 16}
    path: {type: line, velocity: [0.4 m/s, 0 m/s]}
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
  confinement:
    type: visco_elastic_buffer
    between: [[fluid, floor], [fluid, ceiling]]
    k: 0.5 N/m
    de0: 6 cm
    z: 0.5 N*s/m
    dv0: 6 cm
  obstacle:
    type: visco_elastic_buffer
    between: [[fluid, obstacle]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
