# E2 in the regime of a Kelvin-Helmholtz roll-up (docs/model.md, "Regimes"): a
# seeded, subsonic double shear layer in E3's fluid (the paper's buffer pressure
# and thresholded viscosity between all particles).
#
# Choices, each with its reason:
# - two tanh layers of vorticity thickness δω = 0.4 m and ΔU = 0.11 m/s in a box
#   periodic in x and y (initial_flow: double_shear_layer): no walls, and the two
#   layers 4 δω apart hardly feel each other;
# - the box two most unstable wavelengths long, 2π δω / 0.889 = 2.83 m (Michalke
#   1964; 2 x 2.84 m, whole lattice rows), seeded at it with ε = 5 % of ΔU (the criterion needs a wavelength of
#   at most half the box, to tell a roll-up from a mode of the box itself);
# - ΔU = 0.11 m/s, from the regime measured in this fluid (`mifluid characterize`:
#   c = 0.19 m/s, nu = 1.4e-3 m²/s at this shear): ΔU / c = 0.59 (convective Mach
#   0.3) and Re_δ = 31. The fluid leaves a narrow window: Re_δ / Ma = c δω / nu is
#   about 52 at δω = 0.4 m, where Re_δ >= 30 and Ma <= 0.6 need 50;
# - 4 cm lattice: 10 particles across δω;
# - the two layers' particles in two groups (inner, between the layers; outer),
#   so that the Kelvin-Helmholtz criterion reads the interface from their colour;
# - 120 s: about 6 inviscid growth times δω / (0.190 ΔU) = 19 s.
name: e2_layer
description: a seeded subsonic double shear layer in E3's fluid
dimension: 2
time_step: 1/1050 s
duration: 120 s
output_interval: 0.5 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [5.68 m, 3.2 m]
  periodic: [true, true]
groups:
  inner:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.82 m], upper: [5.68 m, 2.39 m], spacing: 4 cm,
            jitter: 2 mm}
  outer:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [5.68 m, 3.2 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: box, lower: [0 m, 0.8 m], upper: [5.68 m, 2.4 m]}]}
initial_flow:
  type: double_shear_layer
  groups: [inner, outer]
  lower: 0.8 m
  upper: 2.4 m
  difference: 0.11 m/s
  thickness: 0.4 m
  seed: 0.05
  wavelength: 2.84 m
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
