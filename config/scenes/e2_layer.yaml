# E2 in the regime of a Kelvin-Helmholtz roll-up (docs/model.md, "Regimes"): a
# seeded, subsonic double shear layer in E3's fluid (the paper's buffer pressure
# and thresholded viscosity between all particles).
#
# Choices, each with its reason:
# - two tanh layers of vorticity thickness δω = 0.3 m and ΔU = 0.1 m/s in a box
#   periodic in x and y (initial_flow: double_shear_layer): no walls, and the two
#   layers 4 δω apart hardly feel each other;
# - the box one most unstable wavelength long, 2π δω / 0.889 = 2.12 m (Michalke
#   1964), seeded at it with ε = 5 % of ΔU;
# - ΔU = 0.1 m/s: E3's fluid carries sound at about 0.18 m/s (`mifluid
#   characterize`), so the convective Mach number ΔU / 2c is about 0.28;
# - 4 cm lattice: 7.5 particles across δω;
# - the two layers' particles in two groups (inner, between the layers; outer),
#   so that the Kelvin-Helmholtz criterion reads the interface from their colour;
# - 120 s: about 7 inviscid growth times δω / (0.190 ΔU) = 16 s.
name: e2_layer
description: a seeded subsonic double shear layer in E3's fluid
dimension: 2
time_step: 1/1050 s
duration: 120 s
output_interval: 0.5 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [2.12 m, 2.4 m]
  periodic: [true, true]
groups:
  inner:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.62 m], upper: [2.12 m, 1.79 m], spacing: 4 cm,
            jitter: 2 mm}
  outer:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [2.12 m, 2.4 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: box, lower: [0 m, 0.6 m], upper: [2.12 m, 1.8 m]}]}
initial_flow:
  type: double_shear_layer
  groups: [inner, outer]
  lower: 0.6 m
  upper: 1.8 m
  difference: 0.1 m/s
  thickness: 0.3 m
  seed: 0.05
  wavelength: 2.12 m
interactions:
  pressure:                   # A.2 between all fluid particles: the paper's pressure
    type: buffer
    between: [[inner, inner], [inner, outer], [outer, outer]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # A.3 between all fluid particles
    type: viscous
    between: [[inner, inner], [inner, outer], [outer, outer]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
