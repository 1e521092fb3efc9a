"""A scene exported with mifluid lammps runs in LAMMPS on 2 MPI ranks, and its dump, imported,
is mifluid's own run to round-off; what LAMMPS cannot reproduce exactly is refused by name."""

import os
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest
from conftest import SCENES

from mifluid.apps import cli
from mifluid.errors import UsageError
from mifluid.io import trajectory
from mifluid.scene import load_scene
from mifluid.study.lammps_deck import approximations, refusals, write_deck

BIN = pathlib.Path(sys.executable).parent
LMP, MPIRUN = shutil.which("lmp", path=str(BIN)), shutil.which("mpirun", path=str(BIN))
needs_lammps = pytest.mark.skipif(
    (LMP is None or MPIRUN is None) and os.environ.get("MIFLUID_REQUIRE_LAMMPS") != "1",
    reason="the lammps and mpich wheels ([test] extra) are not installed")
QUICK = ["--set", "duration=0.1 s", "--set", "output_interval=0.02 s"]


def run_in_lammps(scene_file, folder, extra=()):
    overrides = [*QUICK, *extra]
    assert cli.main(["lammps", str(scene_file), *overrides, "-o", str(folder / "deck")]) == 0
    done = subprocess.run([MPIRUN, "-np", "2", LMP, "-in", "in.mifluid", "-log", "none",
                           "-screen", "none"], cwd=folder / "deck", timeout=300)
    assert done.returncode == 0
    assert cli.main(["import", str(folder / "deck" / "trajectory.dump"), "--scene",
                     str(scene_file), *overrides, "-o", str(folder / "lammps.nc")]) == 0
    assert cli.main(["run", str(scene_file), *overrides, "-o", str(folder / "ours.nc")]) == 0
    return trajectory.read(folder / "lammps.nc"), trajectory.read(folder / "ours.nc")


@needs_lammps
@pytest.mark.parametrize("extra", [[], ["--set", "output_interval=0.05 s"]],
                         ids=["ends_on_a_frame", "ends_between_frames"])
def test_an_exported_scene_on_two_ranks_is_mifluid_s_run_to_round_off(tmp_path, extra):
    """Frames every 21 steps (the run's 105 steps end on one) or every 52 (they end between
    frames): LAMMPS dumps at mifluid's frames, the last one included."""
    theirs, ours = run_in_lammps(SCENES / "example.yaml", tmp_path, extra)
    assert theirs.attrs["lammps_deck_scene"] == "the scene given is the deck's (scene.yaml)"
    assert theirs.sizes == ours.sizes
    assert np.array_equal(theirs.time.values, ours.time.values)
    for name, scale in (("x", 1.0), ("y", 1.0), ("vx", 0.2), ("vy", 0.2),
                        ("kinetic_energy", 1.6), ("potential_energy", 2.9),
                        ("group_force_x", 63.0), ("group_force_y", 63.0)):
        difference = np.abs(theirs[name].values - ours[name].values).max()
        assert difference < 1e-12 * scale, (name, difference)
    assert np.all(np.isnan(theirs.momentum_exchange_x.values))   # needs every step: not known
    assert cli.main(["analyze", str(tmp_path / "lammps.nc"), "--layers", "upper", "lower"]) == 0


@needs_lammps
def test_fixed_masses_and_gravity_map_exactly(tmp_path):
    """A fixed post in a falling gas: the post is not integrated, gravity is fix gravity."""
    scene = tmp_path / "post.yaml"
    scene.write_text(
        "name: post\ndimension: 2\ntime_step: 1/1050 s\nduration: 1 s\noutput_interval: 0.1 s\n"
        "box: {lower: [0 m, 0 m], upper: [1 m, 1 m], periodic: [true, false]}\n"
        "groups:\n"
        "  gas: {mass: 0.05 kg, gravity: [0 m/s^2, -9.81 m/s^2], velocity_noise: 0.05 m/s,\n"
        "        place: {type: lattice, lower: [0.1 m, 0.3 m], upper: [0.9 m, 0.9 m],\n"
        "                spacing: 3 cm}}\n"
        "  post: {mass: 1 kg, motion: fixed, place: {type: lattice, lower: [0.4 m, 0.1 m],\n"
        "         upper: [0.6 m, 0.25 m], spacing: 3 cm}}\n"
        "interactions:\n"
        "  p: {type: visco_elastic_buffer, between: [[gas, gas], [gas, post]], k: 0.15 N/m,\n"
        "      de0: 5 cm, z: 0.5 N*s/m, dv0: 3.5 cm}\n")
    theirs, ours = run_in_lammps(scene, tmp_path)
    for name in ("x", "y", "vx", "vy"):
        assert np.nanmax(np.abs(theirs[name].values - ours[name].values)) < 1e-11, name
    post = trajectory.group_index(ours, "post")
    assert np.abs(theirs.group_force_y.values[post] - ours.group_force_y.values[post]).max() < 1e-10


def test_what_lammps_cannot_reproduce_is_refused_by_place(tmp_path):
    for scene, place in (("e5_source.yaml", "sources.blower"), ("e5_thurible.yaml", "groups."),
                         ("grid_and_paddle.yaml", "interactions.")):
        assert any(line.startswith(place) for line in refusals(load_scene(SCENES / scene))), scene
    with pytest.raises(UsageError, match="cannot run exactly in LAMMPS:\n  sources.blower"):
        write_deck(load_scene(SCENES / "e5_source.yaml"), tmp_path / "deck")
    assert not (tmp_path / "deck").exists()
    assert refusals(load_scene(SCENES / "example.yaml")) == []
    for scene in ("e3_street.yaml", "e4_steady_jet.yaml"):      # forcing: its nearest equivalent
        assert refusals(load_scene(SCENES / scene)) == [], scene
        assert any(line.startswith("forcing.") for line in
                   approximations(load_scene(SCENES / scene))), scene


STREAM = """name: stream
dimension: 2
time_step: 1/100 s
duration: 20 s
output_interval: 1 s
box: {lower: [0 m, 0 m], upper: [1.6 m, 0.8 m], periodic: [true, true]}
groups:
  fluid: {mass: 0.05 kg, velocity: [0.05 m/s, 0 m/s],
          place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [1.6 m, 0.8 m],
                  spacing: 4 cm, jitter: 2 mm, holes: [{type: disc, center: [0.4 m, 0.4 m],
                                                       radius: 15 cm}]}}
  post: {mass: 1 kg, motion: fixed, place: {type: ring, center: [0.4 m, 0.4 m], radius: 10 cm,
                                            count: 12}}
interactions:
  pressure: {type: buffer, between: [[fluid, fluid]], k: 0.15 N/m, de0: 9 cm}
  viscous: {type: viscous, between: [[fluid, fluid]], z: 0.2 N*s/m, dv0: 3.5 cm,
            temperature: 1e-5 J}
  wall: {type: visco_elastic_buffer, between: [[fluid, post]], k: 2 N/m, de0: 5 cm,
         z: 1 N*s/m, dv0: 5 cm}
forcing:
  flow: {groups: [fluid], axis: x, velocity: 0.05 m/s}
  band: {groups: [fluid], axis: x, velocity: 0.05 m/s,
         region: {lower: [1.2 m, 0 m], upper: [1.6 m, 0.8 m]},
         refresh: {time: 1 s, temperature: 1e-5 J}}
"""


@needs_lammps
def test_a_forced_thermal_stream_past_a_post_runs_in_lammps(tmp_path):
    """E3_street's elements on two ranks: a held mean velocity (fix addforce m (U − V) / T)
    and a refreshing band (a Langevin force in its region) hold the stream at U, the band's
    fluid at the medium's temperature, a thermostat per temperature (the post's pairs at
    none); the result names each approximation and is judged like mifluid's own."""
    scene = tmp_path / "stream.yaml"
    scene.write_text(STREAM)
    theirs, ours = run_in_lammps(scene, tmp_path, ["--set", "duration=20 s",
                                                   "--set", "output_interval=1 s"])
    deck = (tmp_path / "deck" / "in.mifluid").read_text()
    assert "# forcing.flow: fix addforce" in deck and "# forcing.band: fix addforce" in deck
    assert "dpd/ext/tstat 1 " in deck and "dpd/ext/tstat 2 " in deck
    assert "forcing.band" in theirs.attrs["lammps_approximations"]
    fluid = theirs.group.values == trajectory.group_index(theirs, "fluid")
    for result in (theirs, ours):
        mean = np.nanmean(result.vx.values[fluid][:, 5:], axis=0)
        assert np.all(np.abs(mean - 0.05) < 0.002), mean           # held at U
        late = result.isel(time=slice(10, None))
        x, vx, vy = (late[name].values[fluid] for name in ("x", "vx", "vy"))
        band = x > 1.25
        kinetic = 0.05 * np.mean((vx[band] - 0.05) ** 2 + vy[band] ** 2) / 2
        assert kinetic == pytest.approx(1e-5, rel=0.15)             # the band's temperature
    assert cli.main(["analyze", str(tmp_path / "lammps.nc"), "--obstacle", "post"]) == 0


@needs_lammps
def test_a_temperature_maps_to_dpd_tstat_and_agrees_in_distribution(tmp_path):
    """A lattice at rest heated by the random forces: LAMMPS (its own random numbers) and
    mifluid both bring it to the set kT, within the 2 % of the equipartition test and of each
    other."""
    kT, m = 2e-5, 0.05
    scene = tmp_path / "thermal.yaml"
    scene.write_text(
        "name: thermal\ndimension: 2\ntime_step: 1/4200 s\nduration: 2 s\n"
        "output_interval: 0.025 s\n"
        "box: {lower: [0 m, 0 m], upper: [0.93 m, 0.93 m], periodic: [true, true]}\n"
        "groups:\n  gas: {mass: 0.05 kg, place: {type: lattice, lower: [0 m, 0 m],\n"
        "                 upper: [0.92 m, 0.92 m], spacing: 3.1 cm}}\n"
        "interactions:\n"
        "  p: {type: visco_elastic_buffer, between: [[gas, gas]], k: 0.15 N/m, de0: 9 cm,\n"
        f"      z: 0.5 N*s/m, dv0: 3.5 cm, temperature: {kT} J}}\n")
    results = run_in_lammps(scene, tmp_path, ["--set", "duration=2 s",
                                              "--set", "output_interval=0.025 s"])
    assert "dpd/ext/tstat 1.448" in (tmp_path / "deck" / "in.mifluid").read_text()
    measured = []
    for result in results:
        ds = result.isel(time=slice(20, None))                          # after 0.5 s
        v2 = ds.vx.values ** 2 + ds.vy.values ** 2
        measured.append(m * np.mean(v2) / 2)
    assert measured[0] == pytest.approx(kT, rel=0.02) and measured[1] == pytest.approx(kT, rel=0.02)


@needs_lammps
def test_the_workflow_s_simulate_can_run_a_case_in_lammps(tmp_path):
    """A variant with ``engine: lammps`` (a profile's or its own): the simulate job writes the
    deck beside its output, runs it on its threads as MPI ranks, imports the dump and leaves
    nothing else."""
    scene = tmp_path / "stream.yaml"
    scene.write_text(STREAM)
    output = tmp_path / "runs" / "seed1.nc"
    output.parent.mkdir()
    done = subprocess.run([sys.executable, str(pathlib.Path(__file__).parents[1] / "analysis" /
                                               "simulate.py"), str(scene), str(output),
                           "--seed", "1", "--threads", "2", "--engine", "lammps",
                           "--set", "duration=2 s"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "LAMMPS on 2 MPI rank(s)" in done.stdout
    result = trajectory.read(output)
    assert trajectory.status(result) == "complete" and "forcing.flow" in result.attrs[
        "lammps_approximations"]
    assert sorted(p.name for p in output.parent.iterdir()) == ["seed1.nc"]


def test_a_profile_or_a_variant_chooses_the_engine():
    from mifluid.study.search import plan
    config = {"profile": "cluster", "profiles": {"cluster": {"seeds": [1], "threads": 4,
                                                            "engine": "lammps"}},
              "experiments": {"E": {"title": "t", "scene": "config/scenes/example.yaml",
                                    "variants": {"a": {}, "b": {"engine": "mifluid"}}}}}
    runs = plan(config, root=pathlib.Path(__file__).parents[1])
    assert runs["E", "a"]["engine"] == "lammps" and runs["E", "b"]["engine"] == "mifluid"
    del config["profiles"]["cluster"]["engine"]
    assert plan(config)["E", "a"]["engine"] == "mifluid"


def test_an_import_against_another_scene_is_refused_with_what_differs(tmp_path, capsys):
    """A deck written with --set duration=0.5 s, imported without it, or with another k
    (issue 43, item 4): refused before the dump is read, each differing key named with its two
    values and --set named as the way to match; the same scene passes the check."""
    deck = tmp_path / "deck"
    written = ["--set", "duration=0.5 s"]
    assert cli.main(["lammps", str(SCENES / "example.yaml"), *written, "-o", str(deck)]) == 0
    (deck / "trajectory.dump").write_text("")
    for given, expected in (([], "duration: 0.5 in the deck, 2.0 given"),
                            ([*written, "--set", "interactions.pressure.k=0.3 N/m"],
                             "interactions.pressure.k: 0.15 in the deck, 0.3 given")):
        capsys.readouterr()
        assert cli.main(["import", str(deck / "trajectory.dump"), "--scene",
                         str(SCENES / "example.yaml"), *given,
                         "-o", str(tmp_path / "out.nc")]) == 2
        err = capsys.readouterr().err
        assert expected in err and "--set" in err and "Traceback" not in err
        assert not (tmp_path / "out.nc").exists()
    from mifluid.study.lammps_deck import check_deck_scene
    assert check_deck_scene(load_scene(SCENES / "example.yaml", ["duration=0.5 s"]), deck)
