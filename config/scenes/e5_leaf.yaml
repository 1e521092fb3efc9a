# E5 (paper 3.1): a free light object, "a leaf", in an ascending current: the
# current lifts it, and when the current has spent itself the leaf falls back,
# stirring the fluid on its way.
#
# Choices where the paper is silent (each with its reason):
# - box 1.6 m x 5 m, periodic in x, open in y (nothing confines the fluid:
#   it is viscous only, as in E2, so it needs no walls);
# - the still air: viscous particles (A.3) on a 5 cm lattice up to 4 m (the leaf
#   must not leave the air: in a vacuum it would come back too fast); the current: a
#   column 0.4 m wide and 1 m high of the same particles rising at 1 m/s
#   (a puff of warm air; there are no sources yet to keep it blowing);
# - the leaf: 6 masses of 5 g in a row 2 cm apart (10 cm long, ten times
#   lighter per mass than the air particles), stiff links between all pairs
#   closer than 4.5 cm so that it bends little, gravity -9.81 m/s^2 on it
#   alone, in A.4 contact with the air (de0 = dv0 = 5 cm).
name: e5_leaf
description: a light free object lifted by a rising current, then falling
dimension: 2
time_step: 1/1050 s
duration: 8 s
output_interval: 0.02 s
seed: 1
box:
  lower: [0 m, -1 m]
  upper: [1.6 m, 5 m]
  periodic: [true, false]
  outflow: remove          # what falls out of the box is gone (a leaf in free fall
                           # would soon move more than a contact per step)
groups:
  air:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.025 m, 0.025 m], upper: [1.6 m, 4.0 m], spacing: 5 cm,
            jitter: 2 mm, holes: [{type: box, lower: [0.6 m, 0 m], upper: [1.0 m, 1.0 m]},
                                  {type: disc, center: [0.8 m, 1.2 m], radius: 0.12 m}]}
  current:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.625 m, 0.025 m], upper: [1.0 m, 1.0 m], spacing: 5 cm,
            jitter: 2 mm}
    velocity: [0 m/s, 1 m/s]
  leaf:
    mass: 0.005 kg
    place: {type: lattice, lower: [0.75 m, 1.2 m], upper: [0.85 m, 1.2 m], spacing: 2 cm}
    gravity: [0 m/s^2, -9.81 m/s^2]
interactions:
  viscous:
    type: viscous
    between: [[air, air], [air, current], [current, current]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  stiffness:
    type: linear
    between: [[leaf, leaf]]
    within: 4.5 cm
    k: 50 N/m
    z: 0.05 N*s/m
  contact:
    type: visco_elastic_buffer
    between: [[leaf, air], [leaf, current]]
    k: 1 N/m
    de0: 5 cm
    z: 0.5 N*s/m
    dv0: 5 cm
