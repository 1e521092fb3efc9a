"""The same fluid at a finer resolution: its masses a factor s closer, the fluid kept.

For a group placed on a lattice of spacing a, in D dimensions (a body cut from it follows it):

- spacing, jitter and every threshold of the fluid's own interactions (de0, dv0): × 1/s, so each
  mass keeps its number of neighbours;
- mass m: × 1/s^D, which keeps the mass density ρ = m / a^D;
- stiffness k and damping z: kept, which keeps to first order the sound speed c ∝ a √(k/m) and
  the pairs' viscosity ν ∝ z a² / m (in 2D; the same powers with a^D in the density);
- temperature kT of the random force and of a refreshing band: × 1/s^D, which keeps the
  thermal velocity √(kT / m), so its ratio to the flow's U;
- time step T: × 1/s², which keeps the thermostat's step parameter z T / m (the step
  dependence of DPD's temperature and viscosity) and, more than enough, the elastic margin
  T √(k/m) (× 1/s would do); a run then costs s^(D+2) times the particle-steps.

The lengths of the flow (the box, the body's cut, the bands) and its speeds stay, so Re and Ma
stay as far as ν and c do, and the resolution (particles across D) is s times. To first order
only, and measured (``mifluid characterize`` of the refined scene): E3_street's thermal fluid
keeps c but not ν (at U / D × 0.73 and × 0.61 at s = 1.5 and 2), which z does not restore and
the viscous range does; the workflow re-chooses dv0 for a refined variant
(``characterize --match-viscosity-by dv0``).
"""

from ..errors import UsageError
from ..scene import load_scene


def _cut_from(scene, group):
    """The group and the groups cut from it."""
    return [group] + [name for name, entry in scene["groups"].items()
                      if entry["place"]["type"] == "cut" and entry["place"]["group"] == group]


def refined(scene, group, factor):
    """The ``--set`` overrides that refine ``group``'s fluid of ``scene`` by ``factor`` s
    (module docstring); none for s = 1."""
    scene = load_scene(scene)
    if factor <= 0:
        raise UsageError(f"a refinement factor must be positive, got {factor}")
    place = scene["groups"][group]["place"]
    if place["type"] != "lattice":
        raise UsageError(f"groups.{group}: only a lattice fluid is refined (its place is a "
                         f"{place['type']} placement)")
    if scene["time_step"] == "auto":
        raise UsageError("time_step: auto chooses its own step; give the run's step to refine")
    if factor == 1:
        return []
    volume = factor ** scene["dimension"]
    lower = [box + (corner - box) / factor
             for box, corner in zip(scene["box"]["lower"], place["lower"])]
    overrides = [f"groups.{group}.place.spacing={place['spacing'] / factor!r}",
                 f"groups.{group}.place.jitter={place['jitter'] / factor!r}",
                 f"groups.{group}.place.lower={lower!r}",
                 f"time_step={scene['time_step'] / factor ** 2!r}"]
    members = _cut_from(scene, group)
    overrides += [f"groups.{name}.mass={scene['groups'][name]['mass'] / volume!r}"
                  for name in members]
    for name, entry in scene["interactions"].items():
        inside = [set(pair) <= set(members) for pair in entry["between"]]
        if not any(inside):
            continue
        if not all(inside):
            raise UsageError(f"interactions.{name} joins group {group!r} to other groups too; "
                             "give the fluid's own pairs an interaction of their own to refine")
        overrides += [f"interactions.{name}.{key}={entry[key] / factor!r}"
                      for key in ("de0", "dv0") if entry.get(key)]
        if entry.get("temperature"):
            overrides.append(f"interactions.{name}.temperature={entry['temperature'] / volume!r}")
    for name, entry in scene["forcing"].items():
        if entry.get("refresh") and entry["refresh"]["temperature"] and group in entry["groups"]:
            overrides.append(f"forcing.{name}.refresh.temperature="
                             f"{entry['refresh']['temperature'] / volume!r}")
    return overrides
