# E5, figure 5 of the paper: the thurible. A censer (a stiff ring of masses)
# hangs on a chain of masses and links from a pivot that a hand swings; the
# censer swings through a viscous smoke-like medium, which pushes back on it,
# and gives off incense smoke from a source on its top.
#
# Choices where the paper is silent (each with its reason):
# - box 2.4 m wide, periodic in x, open in y; gravity -9.81 m/s^2 on the chain
#   and the censer only (the medium is neutrally buoyant smoke);
# - the pivot swings horizontally, 0.15 m at 0.5 Hz (a gentle swing of the hand,
#   below the pendulum's own 0.7 Hz);
# - chain: 4 masses of 20 g, 10 cm apart, stiff links (k = 200 N/m); censer:
#   8 masses of 0.1 kg on a 5 cm ring, all pairs linked (k = 200 N/m): rigid
#   enough, K' = 2e-3;
# - the medium: viscous particles (A.3 as E2) on a 5 cm lattice, 2 mm jitter,
#   in A.4 contact with the censer and the chain;
# - incense: 40 masses per second at 0.3 m/s out of the censer's top (turning
#   with it), 30 deg spread, 3 cm wide, in A.3 contact with the medium and
#   itself (the same kind of fluid), removed when it leaves the box.
name: e5_thurible
description: a censer on a chain, swung from a moving pivot through a viscous medium
dimension: 2
time_step: 1/1050 s
duration: 6 s
output_interval: 0.02 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [2.4 m, 2.0 m]
  periodic: [true, false]
  outflow: remove
groups:
  pivot:
    mass: 1 kg
    motion: driven
    place: {type: points, positions: [[1.2 m, 1.6 m]]}
    path: {type: oscillation, amplitude: [0.15 m, 0 m], frequency: 0.5 Hz}
  chain:
    mass: 0.02 kg
    place: {type: points, positions: [[1.2 m, 1.5 m], [1.2 m, 1.4 m], [1.2 m, 1.3 m],
                                      [1.2 m, 1.2 m]]}
    gravity: [0 m/s^2, -9.81 m/s^2]
  censer:
    mass: 0.1 kg
    place: {type: ring, center: [1.2 m, 1.1 m], radius: 5 cm, count: 8}
    gravity: [0 m/s^2, -9.81 m/s^2]
  smoke:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.025 m, 0.5 m], upper: [2.4 m, 1.4 m], spacing: 5 cm,
            jitter: 2 mm, holes: [{type: disc, center: [1.2 m, 1.1 m], radius: 12 cm},
                                  {type: box, lower: [1.12 m, 1.1 m], upper: [1.28 m, 1.4 m]}]}
  incense:
    mass: 0.05 kg
    place: {type: reserve, count: 241}
interactions:
  chain_links:               # A.1 along the chain and to the pivot (rest length: initial)
    type: linear
    between: [[pivot, chain], [chain, chain]]
    within: 10.5 cm
    k: 200 N/m
    z: 0.2 N*s/m
  censer_frame:              # A.1: every pair of the ring, and the ring to the chain's end
    type: linear
    between: [[censer, censer], [censer, chain]]
    within: 10.5 cm
    k: 200 N/m
    z: 0.2 N*s/m
  smoke_viscous:             # A.3 within the medium
    type: viscous
    between: [[smoke, smoke], [smoke, incense], [incense, incense]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  contact:                   # A.4: the censer and the chain push the medium and feel it back
    type: visco_elastic_buffer
    between: [[smoke, censer], [smoke, chain]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
sources:
  incense:
    group: incense
    object: censer
    position: [1.2 m, 1.15 m]
    direction: [0, 1]
    speed: 0.3 m/s
    rate: 40 Hz
    spread: 30 deg
    width: 3 cm
