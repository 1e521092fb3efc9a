# The numbers README.md quotes from the main job's results (`make run`, the quick profile), and
# where those results hold them (mifluid.study.quoted). `make run` writes
# results/readme_numbers.md, each quote beside its results; tests/test_quoted.py checks that
# each text below is in the README, and the phenomenon suite (`make phenomena`) checks the
# quotes of the regime numbers it measures. When a result changes, change the README and the
# quote here together.
#
#   text    the README passage that quotes it (white space as in any line wrapping)
#   number  the number as the passage writes it: a value, or a range a-b (smallest to largest)
#   table   minimal_models, minimal_search, fidelity (results/NAME.csv), or criteria (the judged
#           run's results/criteria/EXPERIMENT/VARIANT/seedSEED.json, `column` a key of the
#           verdict's details; seed 1 unless `seed` says)
#   where   the rows: column: value (or a list of values)
#   scale   the factor from the result to the number as written (100: a percentage)
#
# The regime columns of minimal_models are those of the first seed.

# What the quick table says about the paper
- text: "E3's fluid at Mach 1.2-1.7 on its measured wake speed"
  number: "1.2-1.7"
  table: minimal_models
  where: {experiment: E3, phenomenon: von_karman}
  column: mach
- text: "E1's and E2's with no sound and Re 0.6-4.3"
  number: "0.6-4.3"
  table: minimal_models
  where: {experiment: [E1, E2], phenomenon: [curls, kelvin_helmholtz]}
  column: reynolds
- text: "the paper's jet (Re 198) shows none in either seed"
  number: "198"
  table: minimal_models
  where: {experiment: E4_jet, variant: jet, phenomenon: curls}
  column: reynolds
- text: "does not roll up with the paper's interactions (Re_δ 33, Ma 0.59)"
  number: "33"
  table: minimal_models
  where: {experiment: E2_layer, variant: pressure_and_viscosity, phenomenon: kelvin_helmholtz}
  column: reynolds
- text: "does not roll up with the paper's interactions (Re_δ 33, Ma 0.59)"
  number: "0.59"
  table: minimal_models
  where: {experiment: E2_layer, variant: pressure_and_viscosity, phenomenon: kelvin_helmholtz}
  column: mach
- text: "K-H present in both seeds at Re_δ 92, Ma 0.59, a liquid"
  number: "92"
  table: minimal_models
  where: {experiment: E2_layer, variant: pressure_only, phenomenon: kelvin_helmholtz}
  column: reynolds
- text: "K-H present in both seeds at Re_δ 92, Ma 0.59, a liquid"
  number: "0.59"
  table: minimal_models
  where: {experiment: E2_layer, variant: pressure_only, phenomenon: kelvin_helmholtz}
  column: mach
- text: "sheds a Kármán street by every check in both seeds (Re 73 on its measured free stream and D, Ma 0.49, a liquid"
  number: "73"
  table: minimal_models
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: reynolds
- text: "sheds a Kármán street by every check in both seeds (Re 73 on its measured free stream and D, Ma 0.49, a liquid"
  number: "0.49"
  table: minimal_models
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: mach
- text: "(Re_δ 14 on the measured ΔU and δω 0.22 m, 5.5 particles across δω"
  number: "14"
  table: minimal_models
  where: {experiment: E4_steady_jet, variant: held, phenomenon: kelvin_helmholtz}
  column: reynolds
- text: "(Re_δ 14 on the measured ΔU and δω 0.22 m, 5.5 particles across δω"
  number: "0.22"
  table: minimal_models
  where: {experiment: E4_steady_jet, variant: held, phenomenon: kelvin_helmholtz}
  column: length_m
- text: "(Re_δ 14 on the measured ΔU and δω 0.22 m, 5.5 particles across δω"
  number: "5.5"
  table: minimal_models
  where: {experiment: E4_steady_jet, variant: held, phenomenon: kelvin_helmholtz}
  column: resolution
- text: "its curls' Re is 50, below 100"
  number: "50"
  table: minimal_models
  where: {experiment: E4_steady_jet, variant: held, phenomenon: curls}
  column: reynolds

# The search's grid
- text: "classical rows in 66 % of the frames after formation in seed 2 and in 46 % in seed 1"
  number: "66"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick~no_viscous, phenomenon: von_karman}
  column: street_frame_fraction
  seed: 2
  scale: 100
- text: "classical rows in 66 % of the frames after formation in seed 2 and in 46 % in seed 1"
  number: "46"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick~no_viscous, phenomenon: von_karman}
  column: street_frame_fraction
  scale: 100
- text: "Re 12 or Ma 0.72"
  number: "12"
  table: minimal_search
  where: {experiment: E3_street, variant: re95_quick, simplification: linear_pressure,
          phenomenon: von_karman}
  column: reynolds
- text: "Re 12 or Ma 0.72"
  number: "0.72"
  table: minimal_search
  where: {experiment: E3_street, variant: re95_quick, simplification: half_particles,
          phenomenon: von_karman}
  column: mach

# The same box (results/fidelity.csv)
- text: "re95_quick (Re 73 measured): the same box sheds at St 0.176"
  number: "0.176"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: same_box_strouhal
- text: "the particles at 0.226, 28 % above it"
  number: "0.226"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: measured
- text: "(C_d 1.94 against 1.72, a closed wake of 1.08 D against 1.70 D)"
  number: "1.94"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: drag_coefficient
- text: "(C_d 1.94 against 1.72, a closed wake of 1.08 D against 1.70 D)"
  number: "1.72"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: same_box_drag_coefficient
- text: "(C_d 1.94 against 1.72, a closed wake of 1.08 D against 1.70 D)"
  number: "1.08"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: wake_length_d
- text: "(C_d 1.94 against 1.72, a closed wake of 1.08 D against 1.70 D)"
  number: "1.70"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: same_box_wake_length_d
- text: "with 226 masses inside the ring crossing it at 0.04 U"
  number: "226"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: fluid_inside_body
- text: "with 226 masses inside the ring crossing it at 0.04 U"
  number: "0.04"
  table: fidelity
  where: {experiment: E3_street, variant: re95_quick}
  column: flow_through_body_u

# The quick profile's street, as its judge read it (seed 1 on the 2-core AMD EPYC znver3)
- text: "classical rows in 88 % of the 101 frames after formation"
  number: "88"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: street_frame_fraction
  scale: 100
- text: "classical rows in 88 % of the 101 frames after formation"
  number: "101"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: formed_frames
- text: "0.86 U, St 0.226 ± 0.001 in the probe"
  number: "0.86"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: convection_U
- text: "0.86 U, St 0.226 ± 0.001 in the probe"
  number: "0.226"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: probe_strouhal
- text: "0.226 and 0.226 in the mirrored ones"
  number: "0.226"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: probe_left_strouhal
- text: "0.226 and 0.226 in the mirrored ones"
  number: "0.226"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: probe_right_strouhal
- text: "0.229 in the lift"
  number: "0.229"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: von_karman}
  column: lift_strouhal
- text: "Ma 0.49, a liquid, C_d 1.94"
  number: "1.94"
  table: criteria
  where: {experiment: E3_street, variant: re95_quick, phenomenon: two_way_force}
  column: drag_coefficient
