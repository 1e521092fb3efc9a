"""Settling before t = 0: the scene's placed groups at rest with their interactions.

A body cut from a fluid's lattice keeps the lattice's order at its surface, and the fluid
slips along it. Cut after the fluid has settled (melted, in a fluid with a temperature), it has
the liquid's own disorder at its surface: the frozen-fluid wall of DPD practice. The settling
run is the scene with

- duration ``settle``, one frame at its end;
- the cut groups still part of the group they are cut from; the reserve groups absent;
- no forcing, sources or initial flow; every group's velocity zero (its velocity noise kept);
  driven groups held where they start;
- the interactions between the groups it has.

Its last positions and velocities are where the scene's placed groups start
(:class:`.Simulation` runs it and passes them to :func:`.model.build_system`), and the cut
groups are cut from them.
"""

import copy


def settling_scene(scene):
    """The scene dict of the settling run of a validated ``scene`` (module docstring)."""
    kept = {name: entry for name, entry in scene["groups"].items()
            if entry["place"]["type"] not in ("cut", "reserve")}
    groups = {}
    for name, entry in kept.items():
        group = {**copy.deepcopy(entry), "velocity": None, "gravity": None}
        if group["motion"] == "driven":
            group.update(motion="fixed", path=None)
        groups[name] = group
    interactions = {}
    for name, entry in scene["interactions"].items():
        between = [pair for pair in entry["between"] if set(pair) <= set(kept)]
        if between:
            interactions[name] = {**copy.deepcopy(entry), "between": between}
    return {"name": f"{scene['name']}_settle",
            "description": f"{scene['name']} settling at rest for {scene['settle']:.6g} s",
            "dimension": scene["dimension"], "time_step": scene["time_step"],
            "integrator": scene["integrator"], "duration": scene["settle"],
            "output_interval": scene["settle"], "seed": scene["seed"],
            "box": copy.deepcopy(scene["box"]), "groups": groups, "interactions": interactions}
