"""A scene as a LAMMPS input (``mifluid lammps``), and a LAMMPS dump back as a result
(``mifluid import``): LAMMPS as the engine of a scene too big for one machine.

The mapping is exact where the models are the same (docs/model.md): masses of one group are a
type; thresholded elastic pairs are ``harmonic/cut`` with K = k/2 and cutoff de0, thresholded
viscous pairs ``dpd/ext/tstat`` with gamma = z and cutoff dv0 (``hybrid/overlay``), at the
scene's temperature T = kT / k_B (0 without one: then exact; with one, LAMMPS draws its own
random numbers, so the runs agree in distribution, not number for number); fixed masses are not integrated; gravity is ``fix gravity``; periodic axes
are ``p``, open ones (masses kept) ``m``. The integrators agree: LAMMPS's velocity Verlet
computes the viscous forces with v(n − ½) = (x(n) − x(n−1)) / T, as the CORDIS scheme does, once
its first half-kick is given the velocity v(0) + T F(0) / 2m (the deck does this before the
run). The dump's full-step velocities are turned back into v(n − ½) by the importer.

What LAMMPS runs by its nearest equivalent is named (:func:`approximations`) in the deck and
in the imported result (``lammps_approximations``): a held mean velocity is ``fix addforce``
of m (U − V) / T on each member in its region, V their mean velocity (``vcm``) at the half
step, so the mean returns to U within a step instead of being set to it after each step; a
refreshing band is a Langevin force −m (v − V) / τ + √(2 m kT / (τ T)) ξ there (``fix
addforce`` with LAMMPS's own normal numbers), mifluid's Ornstein-Uhlenbeck step to first
order in T / τ. What LAMMPS cannot reproduce at all is refused, each named with its place in
the scene: sources, driven groups (``fix move`` gives a mass its analytic velocity; mifluid
uses the backward difference), links (linear interactions), masses removed at open sides,
integrators other than ``cordis``.
"""

import pathlib

import numpy as np
import yaml

from ..constants import FREE
from ..errors import UsageError
from ..io import trajectory
from ..io.atomic import write_text
from ..scene.format import frame_steps

DUMP = "trajectory.dump"


def refusals(scene):
    """What of ``scene`` (normalised) LAMMPS cannot run exactly: a list of 'place: why'."""
    found = []
    if scene["integrator"] != "cordis":
        found.append(f"integrator: {scene['integrator']} (only cordis maps to fix nve exactly)")
    for name in scene["sources"]:
        found.append(f"sources.{name}: LAMMPS has no source of masses")
    for name, group in scene["groups"].items():
        if group["motion"] == "driven":
            found.append(f"groups.{name}.path: fix move gives the analytic velocity, mifluid "
                         "the backward difference (X(n) - X(n-1)) / T")
    for name, interaction in scene["interactions"].items():
        if interaction["type"] == "linear":
            found.append(f"interactions.{name}: links (linear interactions) are not mapped")
    if scene["box"]["outflow"] == "remove" and not all(scene["box"]["periodic"]):
        found.append("box.outflow: remove (LAMMPS would keep or lose masses otherwise)")
    return found


def approximations(scene):
    """What of ``scene`` (normalised) LAMMPS runs by its nearest equivalent: 'place: how'."""
    found = []
    if any(interaction.get("temperature", 0.0) > 0 for interaction in
           scene["interactions"].values()):
        found.append("interactions: the random pair forces are LAMMPS's own numbers "
                     "(dpd/ext/tstat): the runs agree in distribution, not number for number")
    return found + [f"forcing.{name}: {_forcing_approximation(forcing['refresh'])}"
                    for name, forcing in scene["forcing"].items()]


def _forcing_approximation(refresh):
    """How a forcing (with a ``refresh`` or None) runs in LAMMPS, in words."""
    if refresh is None:
        return ("fix addforce m (U - V) / T on each member in the region, V their mean "
                "velocity at the half step (mifluid sets the mean to U after each step)")
    return ("fix addforce of a Langevin force -m (v - V) / tau + sqrt(2 m kT / (tau T)) xi in "
            "the region, LAMMPS's normal numbers (mifluid's exact Ornstein-Uhlenbeck step, to "
            "first order in T / tau)")


BOLTZMANN = 1.380649e-23     # J/K: LAMMPS's si units take temperatures in kelvin


def _number(value):
    return f"{float(value):.17g}"


def data_file(sim):
    """The LAMMPS data file (atomic style) of the simulation's initial state."""
    system = sim.system
    dim, n = system.dimension, system.n
    lower, upper = np.full(3, -0.5), np.full(3, 0.5)
    lower[:dim], upper[:dim] = system.box.lower, system.box.upper
    positions, velocities = np.zeros((n, 3)), np.zeros((n, 3))
    positions[:, :dim], velocities[:, :dim] = sim.positions, sim.velocities
    masses = [float(system.mass[system.group == g][0]) if np.any(system.group == g) else 1.0
              for g in range(len(system.group_names))]
    lines = [f"LAMMPS data file: mifluid scene {sim.scene['name']}", "",
             f"{n} atoms", f"{len(masses)} atom types", ""]
    lines += [f"{_number(lo)} {_number(hi)} {a}lo {a}hi" for lo, hi, a in zip(lower, upper, "xyz")]
    lines += ["", "Masses", ""]
    lines += [f"{g + 1} {_number(m)}  # {system.group_names[g]}" for g, m in enumerate(masses)]
    lines += ["", "Atoms # atomic", ""]
    lines += [f"{i + 1} {system.group[i] + 1} " + " ".join(map(_number, positions[i]))
              for i in range(n)]
    lines += ["", "Velocities", ""]
    lines += [f"{i + 1} " + " ".join(map(_number, velocities[i])) for i in range(n)]
    return "\n".join(lines) + "\n"


def input_deck(sim, steps, every):
    """The LAMMPS input that runs ``steps`` steps, dumping every ``every`` steps."""
    lines = setup_lines(sim)
    lines += ["compute pe all pe/atom pair",
              f"dump trajectory all custom {every} {DUMP} id type x y z vx vy vz fx fy fz c_pe",
              "dump_modify trajectory sort id format float %.17g", f"thermo {every}",
              *start_lines(sim),
              f"run {steps} pre no     # keeps F(0): a new setup would recompute it with v(0)"]
    return "\n".join(lines) + "\n"


def start_lines(sim):
    """F(0) with v(−½), then the first half-kick: the lines before a deck's run."""
    dim, T = sim.system.dimension, sim.T
    return ["run 0 post no     # F(0) with v(-1/2), the scene's velocities; dumps step 0",
            "# the first half-kick: v(0) = v(-1/2) + T F(0) / 2m, so that v(1/2) = v(-1/2) + "
            "T F(0) / m",
            *[f"variable kick_{a} atom v{a}+f{a}*{_number(T)}/(2*mass)" for a in "xyz"[:dim]],
            "velocity free set " + " ".join(f"v_kick_{a}" for a in "xyz"[:dim]) +
            " NULL" * (3 - dim)]


def setup_lines(sim, data="scene.data"):
    """The deck's model: units, box, the masses read from ``data``, pairs, fixes (the forcing
    included), without output or runs."""
    system, T = sim.system, sim.T
    dim, pairs, names = system.dimension, system.pairs, system.group_names
    cutoff = max(float(np.max(pairs.de0)), float(np.max(pairs.dv0)), 1e-9)
    periodic = list(system.box.wrap[:dim] > 0) + [True] * (3 - dim)
    free_types = sorted({int(g) + 1 for g in system.group[system.motion == FREE]})
    held_types = sorted({int(g) + 1 for g in system.group[system.motion != FREE]})
    viscous = (pairs.dv0 > 0) & (pairs.z > 0)
    # one dpd/ext/tstat per temperature of the viscous pairs (hybrid numbers them if several)
    temperatures = sorted({float(kT) for kT in pairs.kT[viscous]}) or [0.0]
    kT = max(temperatures)
    seed = int(sim.scene["seed"]) + 1
    thermostats = " ".join(f"dpd/ext/tstat {_number(t / BOLTZMANN)} {_number(t / BOLTZMANN)} "
                           f"{_number(cutoff)} {seed + n}" for n, t in enumerate(temperatures))
    instance = {t: "dpd/ext/tstat" + (f" {n + 1}" if len(temperatures) > 1 else "")
                for n, t in enumerate(temperatures)}
    lines = [f"# mifluid scene {sim.scene['name']} as a LAMMPS input (SI units); written by "
             "mifluid lammps", "# run: mpirun -np 2 lmp -in in.mifluid", "units si",
             f"dimension {dim}", "atom_style atomic", "atom_modify map array sort 0 0.0",
             "boundary " + " ".join("p" if p else "m" for p in periodic),
             "comm_modify vel yes", "newton on", f"read_data {data}",
             *([] if kT == 0 else [
                 f"# the random forces of kT = {_number(kT)} J: LAMMPS draws its own numbers, "
                 "so this run agrees with mifluid's in distribution only"]),
             f"pair_style hybrid/overlay harmonic/cut {thermostats}",
             f"pair_coeff * * harmonic/cut 0.0 {_number(cutoff)}",
             *[f"pair_coeff * * {name} 0.0 0.0 0.0 0.0 {_number(cutoff)}"
               for name in instance.values()]]
    for a in range(pairs.ngroups):
        for b in range(a, pairs.ngroups):
            p = a * pairs.ngroups + b
            if pairs.de0[p] > 0 and pairs.k[p] > 0:
                lines.append(f"pair_coeff {a + 1} {b + 1} harmonic/cut {_number(pairs.k[p] / 2)} "
                             f"{_number(pairs.de0[p])}  # {names[a]}-{names[b]} buffer")
            if viscous[p]:
                lines.append(f"pair_coeff {a + 1} {b + 1} {instance[float(pairs.kT[p])]} "
                             f"{_number(pairs.z[p])} 0.0 0.0 0.0 {_number(pairs.dv0[p])}  "
                             f"# {names[a]}-{names[b]} viscous")
    lines += [f"neighbor {_number(sim.skin or 0.25 * cutoff)} bin",
              "neigh_modify every 1 delay 0 check yes", f"timestep {_number(T)}",
              "group free type " + " ".join(map(str, free_types))]
    if held_types:
        lines += ["group held type " + " ".join(map(str, held_types)), "velocity held set 0 0 0"]
    lines.append("fix integrate free nve")
    lines += _forcing_lines(sim)
    for g, name in enumerate(names):
        members = system.group == g
        if np.any(members) and np.any(system.gravity[members] != 0):
            g3 = np.zeros(3)
            g3[:dim] = system.gravity[members][0]
            lines += [f"group {name}_g type {g + 1}",
                      f"fix gravity_{name} {name}_g gravity {_number(np.linalg.norm(g3))} vector "
                      + " ".join(map(_number, g3 / np.linalg.norm(g3)))]
    if dim == 2:
        lines.append("fix flat all enforce2d")
    return lines


def _bound(value):
    return "INF" if not np.isfinite(value) else _number(value)


def _forcing_lines(sim):
    """The deck's lines of the scene's forcing (:func:`approximations`): per forcing f, a group
    of its free members, its region and a ``fix addforce`` whose atom-style variables hold the
    mean velocity (or relax each velocity, at its temperature)."""
    system, T = sim.system, sim.T
    dim = system.dimension
    lines = []
    for f, (name, held) in enumerate(zip(sim.scene["forcing"], system.forcing)):
        members = held.members[system.motion[held.members] == FREE]
        if members.size == 0:
            continue
        types = sorted({int(g) + 1 for g in system.group[members]})
        axis = "xyz"[held.axis]
        lower = list(held.lower) + [-np.inf] * (3 - dim)
        upper = list(held.upper) + [np.inf] * (3 - dim)
        label = f"forcing_{f}"
        refresh = sim.scene["forcing"][name]["refresh"]
        lines += [f"# forcing.{name}: {_forcing_approximation(refresh)}",
                  f"group {label} type " + " ".join(map(str, types)),
                  f"region {label} block " + " ".join(f"{_bound(lo)} {_bound(hi)}"
                                                      for lo, hi in zip(lower, upper))
                  + " units box"]
        U = _number(held.velocity)
        if not held.refresh_time:
            lines.append(f"variable {label} atom mass*({U}-vcm({label},{axis},{label}))/"
                         f"{_number(T)}")
            force = ["0.0"] * 3
            force[held.axis] = f"v_{label}"
        else:
            tau, kT = _number(held.refresh_time), _number(held.refresh_kT)
            force = ["0.0"] * 3
            for a in range(dim):
                target = f"-({U})" if a == held.axis else ""
                seed = int(sim.scene["seed"]) + 2 + 16 * f + a
                lines.append(f"variable {label}_{'xyz'[a]} atom -mass*(v{'xyz'[a]}{target})/{tau}"
                             f"+sqrt(2*{kT}*mass/({tau}*{_number(T)}))*normal(0.0,1.0,{seed})")
                force[a] = f"v_{label}_{'xyz'[a]}"
        lines.append(f"fix {label} {label} addforce {' '.join(force)} region {label}")
    return lines


DECK_SCENE = "scene.yaml"        # beside the deck: the normalised scene it was written from


def write_deck(scene, folder, threads=None):
    """Write ``scene.data``, ``in.mifluid`` and ``scene.yaml`` (the normalised scene, which
    :func:`import_dump` checks the scene it is given against) for ``scene`` into ``folder``;
    refuses, naming each, the parts LAMMPS cannot reproduce exactly."""
    from ..engine.simulation import Simulation
    problems = refusals(scene)
    if problems:
        raise UsageError("the scene cannot run exactly in LAMMPS:\n  " + "\n  ".join(problems))
    sim = Simulation(scene, threads=threads, check_stability=False)
    every = frame_steps(scene["output_interval"], sim.T)
    steps = int(round(scene["duration"] / sim.T))
    folder = pathlib.Path(folder)
    write_text(data_file(sim), folder / "scene.data")
    write_text(input_deck(sim, steps, every), folder / "in.mifluid")
    write_text(yaml.safe_dump(dict(scene), sort_keys=False), folder / DECK_SCENE)
    return folder / "in.mifluid"


def _flat(value, prefix=""):
    """A nested scene as {dotted key: leaf value}."""
    if not (isinstance(value, dict) and value):
        return {prefix[:-1]: value}
    flat = {}
    for key, item in value.items():
        flat.update(_flat(item, f"{prefix}{key}."))
    return flat


def check_deck_scene(scene, folder):
    """Refuse ``scene`` if the deck in ``folder`` was written from another one (its
    ``scene.yaml``), naming each key that differs and its two values; a folder without one (a
    deck of an older mifluid) is not checked. Returns whether it was."""
    path = pathlib.Path(folder) / DECK_SCENE
    if not path.exists():
        return False
    written = _flat(yaml.safe_load(path.read_text()))
    given = _flat(yaml.safe_load(yaml.safe_dump(dict(scene), sort_keys=False)))
    differ = [f"{key}: {written.get(key, '(absent)')!r} in the deck, "
              f"{given.get(key, '(absent)')!r} given"
              for key in sorted(set(written) | set(given))
              if key != "name" and written.get(key) != given.get(key)]
    if differ:
        raise UsageError(f"{path.parent}: the deck was written from another scene than the one "
                         "given (pass import the --set options given to mifluid lammps):\n  "
                         + "\n  ".join(differ))
    return True


def read_dump(path):
    """The frames of a LAMMPS text dump, one at a time (a street's dump is gigabytes): (step,
    {column: array}) sorted by id."""
    with open(path) as lines:
        number = 0
        while True:
            head = [lines.readline() for _ in range(9)]
            if not head[0]:
                return
            if head[0].rstrip("\n") != "ITEM: TIMESTEP" or not head[8]:
                raise UsageError(f"{path}: line {number + 1}: not a LAMMPS text dump "
                                 f"({head[0][:40]!r})")
            step, count = int(head[1]), int(head[3])
            columns = head[8].split()[2:]
            values = np.loadtxt([lines.readline() for _ in range(count)], ndmin=2)
            order = np.argsort(values[:, columns.index("id")])
            yield step, {c: values[order, j] for j, c in enumerate(columns)}
            number += 9 + count


def import_dump(scene, dump, threads=None):
    """The result (a Dataset in mifluid's layout) of a LAMMPS run of ``scene`` from its
    ``dump`` (refused if the deck beside it was written from another scene:
    :func:`check_deck_scene`): positions wrapped into the box, velocities v(n − ½) = v(n) − T f(n) / 2m (the
    dump of step 0 is made before the first half-kick and holds v(−½) itself),
    energies, momentum and group forces recomputed by mifluid at each frame's state; the
    momentum exchanges, which need every step, are NaN."""
    from ..engine.simulation import Simulation
    checked = check_deck_scene(scene, pathlib.Path(dump).parent)
    sim = Simulation(scene, threads=threads, check_stability=False)
    dim, T = sim.dim, sim.T
    mass = sim.system.mass[:, None]
    for step, columns in read_dump(dump):
        if len(columns["id"]) != sim.n:
            raise UsageError(f"{dump}: step {step} has {len(columns['id'])} atoms, the scene "
                             f"{sim.n} masses")
        x = np.stack([columns[a] for a in "xyz"[:dim]], axis=1)
        v = np.stack([columns[f"v{a}"] for a in "xyz"[:dim]], axis=1)
        f = np.stack([columns[f"f{a}"] for a in "xyz"[:dim]], axis=1)
        sim.step_index = step
        sim.set_positions(x)
        sim.set_velocities(v if step == 0 else v - T * f / (2 * mass))   # step 0: v(-1/2)
        sim.exchange[:] = np.nan
        sim.record(check_energy=False)     # the energy LAMMPS's forcing put in is unknown
    ds = sim.to_dataset()
    ds.attrs["source"] = f"LAMMPS dump {dump}, imported by mifluid"
    ds.attrs["steps"] = sim.step_index
    ds.attrs["lammps_approximations"] = "; ".join(approximations(scene)) or "none: exact"
    ds.attrs["scene_reproduces"] = ("in LAMMPS: the stored scene's deck (mifluid lammps) made "
                                    "the dump this result was read from")
    ds.attrs["lammps_deck_scene"] = ("the scene given is the deck's (scene.yaml)" if checked else
                                     "not checked: no scene.yaml beside the dump")
    return trajectory.mark(ds, "complete")


def run_in_lammps(scene, output, ranks=1):
    """Run ``scene`` in LAMMPS on ``ranks`` MPI ranks (``mpirun`` and ``lmp`` of this Python's
    environment: the lammps and mpich wheels) and write its imported result to ``output``
    atomically: the deck and the dump in a folder beside ``output`` that is removed at the
    end. Refuses, by name, what LAMMPS cannot run (:func:`refusals`); a failed LAMMPS run is
    an :class:`~mifluid.errors.UsageError` with the end of its log."""
    import shutil
    import subprocess
    import sys

    from ..io.atomic import check_output, write_netcdf
    output = pathlib.Path(output)
    check_output(output)
    programs = pathlib.Path(sys.executable).parent
    mpirun, lmp = (shutil.which(name, path=str(programs)) or shutil.which(name)
                   for name in ("mpirun", "lmp"))
    if mpirun is None or lmp is None:
        raise UsageError("LAMMPS is not installed here (the lammps and mpich wheels of the "
                         "test extras: pip install -e '.[test]')")
    folder = output.with_name(f".{output.name}.lammps")
    shutil.rmtree(folder, ignore_errors=True)
    try:
        write_deck(scene, folder)
        done = subprocess.run([mpirun, "-np", str(int(ranks)), lmp, "-in", "in.mifluid",
                               "-log", "lammps.log", "-screen", "none"], cwd=folder)
        if done.returncode != 0:
            log = (folder / "lammps.log").read_text() if (folder / "lammps.log").exists() else ""
            raise UsageError(f"LAMMPS failed on {ranks} rank(s) (exit {done.returncode}):\n"
                             + "\n".join(log.splitlines()[-10:]))
        return write_netcdf(import_dump(scene, folder / DUMP), output)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
