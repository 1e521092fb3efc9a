# E2 (paper 2.1.4, figure 2): two free jets, all particles in thresholded
# viscous interaction (A.3), flowing in opposite directions side by side; once
# they flow steadily a small mass collides with the lower jet and pushes it on
# the upper one. The paper: Kelvin-Helmholtz whirlpools, several layers.
#
# Choices where the paper is silent (each with its reason):
# - box 2.4 m x 1.5 m, periodic in x (an endless mixing layer, no inflow to
#   model), open in y (the jets are free);
# - each jet 2.4 m x 0.3 m on a 3 cm square lattice (80 x 10 = 800 masses per
#   jet): the spacing is below dv0 = 3.5 cm so that neighbours are in viscous
#   contact, as in a continuous fluid;
# - jets at +0.2 m/s and -0.2 m/s (Delta U = 0.4 m/s, the speed scale of the
#   paper's figures), 2 mm jitter so that the lattice is not perfectly regular;
# - a gap of 6 cm (more than dv0) between the jets: the paper's shock "pushes
#   the lower jet on the upper jet", so they flow side by side, laminar, until
#   it does;
# - the shock: one 0.5 kg mass (a column of the jet) 0.56 m below the lower jet,
#   rising at 1 m/s: its buffer (de0 = 6 cm) touches the jet at t = 0.5 s and
#   hands the column about 0.5 m/s, enough to cross the gap in a tenth of a
#   second; the buffer is stiff enough to move the jet, not to pierce it.
name: e2_jets
description: two jets in thresholded viscous interaction, perturbed by a colliding mass
dimension: 2
time_step: 1/1050 s
duration: 8 s
output_interval: 0.05 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [2.4 m, 1.5 m]
  periodic: [true, false]
groups:
  upper:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.015 m, 0.915 m], upper: [2.4 m, 1.2 m], spacing: 3 cm,
            jitter: 2 mm}
    velocity: [0.2 m/s, 0 m/s]
  lower:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.015 m, 0.555 m], upper: [2.4 m, 0.84 m], spacing: 3 cm,
            jitter: 2 mm}
    velocity: [-0.2 m/s, 0 m/s]
  shock:
    mass: 0.5 kg
    place: {type: points, positions: [[1.2 m, 0.0 m]]}
    velocity: [0 m/s, 1 m/s]
interactions:
  viscous:                    # A.3 within and between the jets: the paper's z and dv0
    type: viscous
    between: [[upper, upper], [upper, lower], [lower, lower]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  impact:                     # A.4: the colliding mass pushes the lower jet and feels it back
    type: visco_elastic_buffer
    between: [[shock, lower]]
    k: 5 N/m
    de0: 6 cm
    z: 1 N*s/m
    dv0: 6 cm
