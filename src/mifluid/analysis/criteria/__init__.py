"""Phenomenon criteria on stored results: each returns a :class:`Verdict`.

A verdict is one row of a pass/fail table: the phenomenon, whether it was
found, the headline value with its unit, the reason in words and the other
measurements (``details``). Every function takes an engine Dataset (the
trajectory layout of :mod:`mifluid.io.trajectory`); the vortex criteria also take a
gridded field from :func:`mifluid.analysis.fields.velocity_field` so that it is
computed once.

The criteria by topic: :mod:`.vortex` (curls, laminar), :mod:`.shear`
(Kelvin-Helmholtz), :mod:`.wake` (Von Kármán, Strouhal, drag), :mod:`.energy`
(dissipation, momentum balance), :mod:`.objects` (feedback), :mod:`.shock`; their
thresholds with the reasons in :mod:`mifluid.analysis.thresholds`. None of them
loads the engine: they read results through :mod:`mifluid.io.trajectory`.
"""

from ...errors import AnalysisError
from ...io import trajectory
from ..fields import fluid_field, velocity_field
from .energy import dissipation, free_kinetic_energy, momentum_balance
from .objects import centre_track, feedback
from .shear import interface_crossings, kelvin_helmholtz, longest_run, two_layers
from .shock import shock
from .verdict import Verdict, write_verdicts
from .vortex import curls, frame_cores, laminar
from .wake import (
    Wake,
    force_along,
    formation_time,
    incoming_speed,
    probe_signal,
    two_way_force,
    von_karman,
    wake,
    wake_formed,
)

# Every phenomenon a criterion judges (config/config.schema.yaml's claims name the same)
PHENOMENA = ("curls", "laminar", "kelvin_helmholtz", "von_karman", "shock", "dissipation",
             "two_way_force", "momentum_balance", "feedback")

__all__ = ["PHENOMENA", "analyze", "centre_track", "curls", "dissipation", "feedback",
           "force_along", "formation_time", "free_kinetic_energy", "incoming_speed",
           "interface_crossings", "judged_field", "kelvin_helmholtz", "laminar", "layers_of",
           "longest_run", "momentum_balance", "probe_signal", "shock", "two_way_force", "Verdict",
           "von_karman", "wake", "Wake", "wake_formed", "write_verdicts"]


def layers_of(ds, layers=None):
    """The two layers a shear-layer criterion compares: those named, else the two free groups
    if there are exactly two, else None."""
    free = trajectory.fluid_groups(ds)
    if layers is None and len(free) == 2:
        layers = free
    return two_layers(ds, layers) if layers is not None else None


def judged_field(ds, layers=None, smoothing=None):
    """The gridded field :func:`analyze` judges a 2D result on: its fluid's velocity, with the
    first layer's colour (see :func:`layers_of`); ``smoothing``: its length (m), if not the
    particles' own."""
    layers = layers_of(ds, layers)
    return fluid_field(ds, smoothing=smoothing, colour=layers[0] if layers else None)


def analyze(ds, layers=None, obstacle=None, until=None, direction=(1.0, 0.0), diameter=None,
            field=None, viscosity=None, sound_speed=None):
    """Every criterion that applies to a result: a list of :class:`Verdict`.

    Always dissipation, and the momentum balance when the scene has sources; in 2D also
    curls, laminar (before ``until``) and shock (along ``direction``); Kelvin-Helmholtz when
    ``layers`` are named or the result has exactly two free groups; Von Kármán and the two-way
    force when an ``obstacle`` group is named. ``field``: the result's :func:`judged_field`,
    if already computed (it is checked to be of the same groups and colour). ``viscosity``
    (m²/s) and ``sound_speed`` (m/s) of the fluid, where measured, give the Reynolds and Mach
    numbers reported beside the theories.
    """
    verdicts = [dissipation(ds)]
    if "sources" in ds.dims:
        verdicts.append(momentum_balance(ds))
    if trajectory.dimension(ds) != 2:
        return verdicts
    free = trajectory.fluid_groups(ds)
    layers = layers_of(ds, layers)
    if obstacle is not None:
        trajectory.group_mask(ds, [obstacle])
    colour = layers[0] if layers else None
    if field is None:
        field = velocity_field(ds, groups=free, colour=colour)
    elif ((field.attrs.get("groups"), field.attrs.get("colour", ""))
          != (" ".join(free), colour or "")):
        raise AnalysisError(f"the field given is of groups {field.attrs.get('groups')!r} with "
                            f"colour {field.attrs.get('colour')!r}; the criteria need the fluid "
                            f"{' '.join(free)!r} with colour {colour or ''!r}")
    cores = frame_cores(field, None)
    verdicts += [curls(ds, field, cores), laminar(ds, until, field, cores), shock(ds, direction)]
    if layers is not None:
        same = set(layers) == set(free)
        verdicts.append(kelvin_helmholtz(ds, layers, field if same else None,
                                         cores if same else None, viscosity, sound_speed))
    if obstacle is not None:
        same = obstacle not in free
        geometry = wake(ds, obstacle, diameter)
        verdicts.append(von_karman(ds, obstacle, field=field if same else None,
                                   geometry=geometry))
        verdicts.append(two_way_force(ds, obstacle, geometry=geometry))
    return verdicts
