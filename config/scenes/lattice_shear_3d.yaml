# 3D: the paper's fluid as a slab of masses on a simple cubic lattice, the upper
# half sliding over the lower one in a box periodic along x and y and open along z.
# Shows the 3D engine and mixed periodic/open axes; small enough to run in seconds.
name: lattice_shear_3d
description: 3D shear of two lattice slabs of paper-parameter fluid
dimension: 3
time_step: 1/1050 s
duration: 0.5 s
output_interval: 0.05 s
seed: 2
box:
  lower: [0 m, 0 m, 0 m]
  upper: [0.4 m, 0.4 m, 0.2 m]
  periodic: [true, true, false]    # masses may leave through the top and bottom
groups:
  top:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.01, 0.01, 0.105], upper: [0.4, 0.4, 0.19], spacing: 3 cm,
            jitter: 1 mm}
    velocity: [0.1 m/s, 0, 0]
  bottom:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.01, 0.01, 0.01], upper: [0.4, 0.4, 0.095], spacing: 3 cm,
            jitter: 1 mm}
    velocity: [-0.1 m/s, 0, 0]
interactions:
  fluid:                        # A.4: buffer repulsion and short-range viscosity together
    type: visco_elastic_buffer
    between: [[top, top], [top, bottom], [bottom, bottom]]
    k: 0.15 N/m
    de0: 9 cm
    z: 5 N*s/m
    dv0: 3.5 cm
