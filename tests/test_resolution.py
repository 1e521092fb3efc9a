"""The same fluid at a finer resolution: the refinement's overrides keep the mass density,
the thermal velocity, the neighbours of each mass and the thermostat's step parameter, and
refuse what they cannot refine."""

import numpy as np
import pytest

from mifluid.engine.model import build_system
from mifluid.errors import UsageError
from mifluid.scene import load_scene
from mifluid.study.resolution import refined

SOLID = ["time_step=1/50 s", "settle=100 s", "groups.fluid.place.holes=[]",
         "interactions.obstacle=null",
         "groups.obstacle.place={type: cut, group: fluid, regions: [{type: disc, "
         "center: [2.4 m, 2.4 m], radius: 39 cm}]}",
         "interactions.pressure.between=[[fluid, fluid], [fluid, obstacle]]",
         "interactions.viscous.between=[[fluid, fluid], [fluid, obstacle]]",
         "forcing.inflow={groups: [fluid], axis: x, velocity: 0.09 m/s, region: {lower: "
         "[8.0 m, 0 m], upper: [9.6 m, 4.8 m]}, refresh: {time: 2 s, temperature: 1e-5 J}}"]


@pytest.mark.parametrize("factor", [1.5, 2.0])
def test_a_refined_fluid_keeps_its_density_thermal_velocity_and_neighbours(factor):
    base = load_scene("config/scenes/e3_street.yaml", SOLID)
    fine = load_scene("config/scenes/e3_street.yaml", SOLID + refined(base, "fluid", factor))
    coarse_system, fine_system = build_system(base), build_system(fine)
    assert fine_system.box.length.tolist() == coarse_system.box.length.tolist()
    count = np.bincount(coarse_system.group), np.bincount(fine_system.group)
    assert count[1].sum() / count[0].sum() == pytest.approx(factor ** 2, rel=0.02)
    mass = [float(np.sum(s.mass[s.group == 0])) for s in (coarse_system, fine_system)]
    assert mass[1] == pytest.approx(mass[0], rel=0.02)                   # ρ kept
    for key in ("de0", "dv0"):
        part = "pressure" if key == "de0" else "viscous"
        assert fine["interactions"][part][key] == pytest.approx(
            base["interactions"][part][key] / factor)
        assert fine["interactions"][part][key] / fine["groups"]["fluid"]["place"]["spacing"] \
            == pytest.approx(base["interactions"][part][key] / 0.04)    # neighbours kept
    for scene in (base, fine):                                          # √(kT/m) kept
        scene["thermal"] = scene["interactions"]["viscous"]["temperature"] / \
            scene["groups"]["fluid"]["mass"]
        scene["band"] = scene["forcing"]["inflow"]["refresh"]["temperature"] / \
            scene["groups"]["fluid"]["mass"]
        scene["step"] = scene["interactions"]["viscous"]["z"] * scene["time_step"] / \
            scene["groups"]["fluid"]["mass"]
    for key in ("thermal", "band", "step"):
        assert fine[key] == pytest.approx(base[key])
    assert fine["interactions"]["pressure"]["k"] == base["interactions"]["pressure"]["k"]
    assert fine["interactions"]["viscous"]["z"] == base["interactions"]["viscous"]["z"]
    body = [s.positions[s.group == 1] for s in (coarse_system, fine_system)]
    radius = [np.hypot(*(b - [2.4, 2.4]).T).max() for b in body]
    assert radius[1] == pytest.approx(radius[0], abs=0.04)              # the body stays


def test_a_refinement_by_one_changes_nothing_and_bad_ones_are_named():
    base = load_scene("config/scenes/e3_street.yaml", SOLID)
    assert refined(base, "fluid", 1) == []
    with pytest.raises(UsageError, match="positive"):
        refined(base, "fluid", 0)
    with pytest.raises(UsageError, match="only a lattice fluid is refined"):
        refined(base, "obstacle", 2)
    with pytest.raises(UsageError, match="joins group 'fluid' to other groups too"):
        refined(load_scene("config/scenes/e3_street.yaml", [          # the ring's pairs too
            "time_step=1/50 s", "interactions.obstacle=null",
            "interactions.pressure.between=[[fluid, fluid], [fluid, obstacle]]"]), "fluid", 2)


def test_a_refined_variant_keeps_its_parent_s_regime_in_the_plan():
    """The full profile's re95_solid_r40: the variant's overrides, then the refinement's; the
    regime it keeps (its z and k re-chosen against it) is re95_solid's; a regime_of that
    names no variant is refused."""
    import copy

    import yaml

    from mifluid.errors import InputError
    from mifluid.study.search import plan
    config = yaml.safe_load(open("config/config.yaml"))
    config["profile"] = "full"
    runs = plan(config)
    fine, base = runs["E3_street", "re95_solid_r40"], runs["E3_street", "re95_solid"]
    assert fine["overrides"][:len(base["overrides"])] == base["overrides"]
    assert fine["overrides"][len(base["overrides"]):] == refined(
        load_scene("config/scenes/e3_street.yaml", base["overrides"]), "fluid", 2)
    assert (fine["keeps"], fine["refine_factor"]) == ("re95_solid", 2)
    assert (base["keeps"], base["refine_factor"]) == (None, 1.0)
    broken = copy.deepcopy(config)
    broken["experiments"]["E3_street"]["variants"]["re95_solid_r40"]["refine_fluid"][
        "regime_of"] = "re95_liquid"
    with pytest.raises(InputError, match="'re95_liquid' is not a variant of E3_street"):
        plan(broken)
