# E5, figure 4 of the paper: a source on a moved object. A hand moves a small
# nozzle along a circle; it blows smoke upward into air at rest. The smoke is
# a jet of emitted masses; what leaves the box is removed.
#
# Choices where the paper is silent (each with its reason):
# - box 2.4 m x 2.0 m, open on every side (smoke leaves; nothing holds the air in,
#   but the air has no pressure and stays where it is unless pushed);
# - air: viscous particles (A.3, E2's z and dv0) on a 5 cm lattice, 2 mm jitter,
#   at rest;
# - nozzle: a ring of 6 masses, 3 cm radius, moved along a circle of 0.25 m radius
#   at 0.2 Hz (a slow stir of the hand, 0.31 m/s), in A.4 contact with the air so
#   that it stirs it and feels it back;
# - smoke: 60 masses of 50 g (the air's mass: lighter ones need a smaller step) per second at 0.8 m/s upward relative to the nozzle,
#   20 deg spread, 2 cm nozzle: in A.3 contact with itself and the air (smoke is
#   the same kind of fluid), none with the nozzle it leaves.
name: e5_source
description: a nozzle moved along a circle blows a jet of smoke into air at rest
dimension: 2
time_step: 1/1050 s
duration: 6 s
output_interval: 0.02 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [2.4 m, 2.0 m]
  outflow: remove
groups:
  air:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.025 m, 0.025 m], upper: [2.4 m, 2.0 m], spacing: 5 cm,
            jitter: 2 mm, holes: [{type: disc, center: [1.2 m, 0.5 m], radius: 8 cm}]}
  nozzle:
    mass: 0.2 kg
    motion: driven
    place: {type: ring, center: [1.2 m, 0.5 m], radius: 3 cm, count: 6}
    path: {type: circle, radius: 0.25 m, frequency: 0.2 Hz, phase: -90 deg}
  smoke:
    mass: 0.05 kg
    place: {type: reserve, count: 361}
interactions:
  viscous:
    type: viscous
    between: [[air, air], [air, smoke], [smoke, smoke]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  frame:                     # A.1: the free variant's nozzle holds together
    type: linear
    between: [[nozzle, nozzle]]
    within: 7 cm
    k: 200 N/m
    z: 0.2 N*s/m
  contact:
    type: visco_elastic_buffer
    between: [[air, nozzle]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
sources:
  blower:
    group: smoke
    object: nozzle
    position: [1.2 m, 0.54 m]
    direction: [0, 1]
    speed: 0.8 m/s
    rate: 60 Hz
    spread: 20 deg
    width: 2 cm
