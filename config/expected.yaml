# The verdicts the phenomenon suite expects (pytest -m phenomena; make phenomena): per
# profile, experiment, variant and claimed phenomenon, what its seeds show together: present,
# absent, in some seeds (present in some, absent in the others), outside regime (its target
# regime bounds the phenomenon and the measured one misses it) or run failed. Recorded from a
# workflow run by analysis/expected.py, never by hand: a change here is a change of what a
# model does, to be reviewed with the change that made it.
quick:
  E1:
    thresholded:
      curls: outside regime
      dissipation: present
    linear:
      curls: outside regime
  E2:
    shock:
      kelvin_helmholtz: outside regime
      laminar: present
    no_shock:
      kelvin_helmholtz: outside regime
      laminar: present
    linear:
      kelvin_helmholtz: outside regime
  E3:
    pressure_and_viscosity:
      von_karman: outside regime
      dissipation: present
    viscous_only:
      von_karman: outside regime
    pressure_only:
      von_karman: outside regime
      dissipation: present
  E3_shock:
    pressure_and_viscosity:
      shock: present
      dissipation: present
    viscous_only:
      shock: present
    pressure_only:
      shock: present
  E4:
    small_slow:
      von_karman: outside regime
    small_fast:
      von_karman: outside regime
    large_slow:
      von_karman: outside regime
  E4_jet:
    jet:
      kelvin_helmholtz: outside regime
      curls: absent
  E4_steady_jet:
    held:
      kelvin_helmholtz: outside regime
      curls: outside regime
  E3_driven:
    subsonic:
      von_karman: outside regime
      dissipation: present
    transonic:
      von_karman: outside regime
  E3_street:
    re95_quick:
      von_karman: present
  E2_layer:
    pressure_and_viscosity:
      kelvin_helmholtz: absent
      curls: outside regime
    pressure_only:
      kelvin_helmholtz: present
      curls: outside regime
  E5_obstacle:
    slow:
      two_way_force: present
    medium:
      two_way_force: present
    fast:
      two_way_force: present
  E5_source:
    moved:
      momentum_balance: present
    fixed:
      momentum_balance: present
    free:
      momentum_balance: present
      feedback: present
    free_in_vacuum:
      momentum_balance: present
  E5_thurible:
    in_medium:
      momentum_balance: present
      feedback: present
    no_contact:
      momentum_balance: present
    hand_gesture:
      momentum_balance: present
      feedback: present
    hand_gesture_no_contact:
      momentum_balance: present
  E5_leaf:
    rising_current:
      feedback: present
      dissipation: present
    still_air:
      feedback: present
    no_contact:
      dissipation: present
