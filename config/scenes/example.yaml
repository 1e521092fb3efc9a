# A small periodic box of the paper's fluid (section 3 parameters), stirred by a
# shear: the top half moves right, the bottom half left. A quick first run.
name: example
description: Paper-parameter particle fluid in a periodic box with an initial shear
dimension: 2
time_step: 1/1050 s          # the paper's T_e
duration: 2 s
output_interval: 0.05 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [1 m, 1 m]
  periodic: [true, true]     # wraps on both axes
groups:
  upper:
    mass: 0.05 kg            # the paper's particle mass
    place: {type: lattice, lower: [0.0125 m, 0.5125 m], upper: [1 m, 1 m], spacing: 2.5 cm,
            jitter: 2 mm}
    velocity: [0.2 m/s, 0 m/s]
  lower:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.0125 m, 0.0125 m], upper: [1 m, 0.5 m], spacing: 2.5 cm,
            jitter: 2 mm}
    velocity: [-0.2 m/s, 0 m/s]
interactions:
  pressure:                   # thresholded elastic (A.2): broad, soft repulsion
    type: buffer
    between: [[upper, upper], [upper, lower], [lower, lower]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # thresholded viscous (A.3): short-range cohesion
    type: viscous
    between: [[upper, upper], [upper, lower], [lower, lower]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
