"""The workflow's figure script on real results: every kind draws, and the rules' command lines
are built right (run by hand here, as Snakemake's script: directive would)."""

import importlib.util
import json
import pathlib
import types

import pytest

from mifluid.apps.cli import main as mifluid
from mifluid.engine.runs import run_to_file
from mifluid.scene import load_scene

ROOT = pathlib.Path(__file__).resolve().parents[1]


def script(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analysis" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def obstacle_run(tmp_path_factory):
    """A short run of the moved obstacle (its wake forms after the run), judged."""
    folder = tmp_path_factory.mktemp("obstacle") / "slow"
    result, fields = folder / "seed1.nc", folder / "fields.nc"
    run_to_file(load_scene(ROOT / "config/scenes/e5_moved_obstacle.yaml", ["duration=0.6 s"]),
                result, progress=False)
    assert script("judge").main([str(result), str(folder / "criteria.json"), "--fields",
                                 str(fields), "--analysis", json.dumps({"obstacle": "obstacle"})]) == 0
    return folder, result, fields


@pytest.mark.parametrize("kind", ["chronogram", "vorticity", "spectra", "objects", "animation"])
def test_every_figure_of_a_run_is_drawn(kind, obstacle_run, tmp_path):
    folder, result, fields = obstacle_run
    out = tmp_path / f"{kind}.{'mp4' if kind == 'animation' else 'png'}"
    extra = {"vorticity": ["--fields", str(fields)],
             "spectra": ["--obstacle", "obstacle", "--fields", str(fields),
                         "--criteria", str(folder / "criteria.json")],
             "objects": ["--object", "obstacle"]}.get(kind, [])
    assert script("figures").main([kind, str(out), str(result), *extra]) == 0
    assert out.stat().st_size > 5_000


def test_the_drag_figure_reads_the_criteria(obstacle_run, tmp_path):
    folder, _, _ = obstacle_run
    out = tmp_path / "drag.png"
    assert script("figures").main(["drag", str(out), str(folder / "criteria.json")]) == 0
    assert out.stat().st_size > 5_000


def test_the_refined_figure_and_its_movie(obstacle_run, tmp_path):
    _, result, _ = obstacle_run
    presence = tmp_path / "presence.nc"
    assert mifluid(["refine", str(result), "-o", str(presence), "--resolution", "40",
                    "--rate", "200 Hz"]) == 0
    strip, movie = tmp_path / "refined.png", tmp_path / "refined.mp4"
    figures = script("figures")
    rule = types.SimpleNamespace(rule="refined_figure")
    rule.output = _Named([str(strip), str(movie)], movie=str(movie))
    rule.input = _Named([str(presence)], runs=str(presence))
    rule.params = _Named([])
    words = figures.rule_arguments(rule)
    assert words == ["refined", str(strip), str(presence), "--movie", str(movie)]
    assert figures.main(words) == 0
    assert strip.stat().st_size > 5_000 and movie_frames(movie) == _frames(presence)


def movie_frames(path):
    """The frames an MP4 holds, as ffmpeg reads them back."""
    import imageio_ffmpeg
    reader = imageio_ffmpeg.read_frames(str(path))
    next(reader)                                   # the metadata
    return sum(1 for _ in reader)


def _frames(presence):
    import xarray as xr
    with xr.open_dataset(presence, decode_times=False) as field:
        return field.sizes["time"]


class _Named(list):
    """A stand-in for Snakemake's named lists: positions and names."""

    def __init__(self, items, **named):
        super().__init__(items)
        self._named = named
        for key, value in named.items():
            setattr(self, key, value)

    def keys(self):
        return self._named.keys()

    def __getitem__(self, key):
        return self._named[key] if isinstance(key, str) else super().__getitem__(key)


def test_the_regime_map_draws_every_kind_of_row(tmp_path):
    table = tmp_path / "regime_map.csv"
    table.write_text(
        "experiment,case,model,phenomenon,temperature_j,reynolds,reynolds_is_lower_bound,mach,"
        "medium_state,target_reynolds_min,target_mach_max,shown,seeds_shown,inside_regime\n"
        "E3_driven,subsonic,buffer + viscous,von_karman,0,60.0,False,0.26,liquid,47,0.3,True,1/1,True\n"
        "E3,viscous_only,viscous,von_karman,0,115.0,False,,glass,47,0.3,False,0/1,False\n"
        "E3,thermal,buffer + viscous + temperature,von_karman,1e-5,80.0,False,0.2,,47,0.3,False,0/1,"
        "False\n"
        "E2,shock~no_viscous,no interaction,kelvin_helmholtz,0,190.0,True,9.1,crystal,30,,False,0/1,"
        "True\n")
    out = tmp_path / "regime_map.png"
    assert script("figures").main(["regime_map", str(out), str(table)]) == 0
    assert out.stat().st_size > 20_000


def test_the_strouhal_figure_draws_streets_and_steady_wakes(tmp_path):
    """A shedding row beside the St curves, a steady one beside the wake length and the drag,
    and an older table without the steady wake's columns."""
    columns = ("experiment,variant,phenomenon,passed,regime,reynolds,mach,measured,stderr,"
               "blockage,wake_length_d,drag_coefficient\n")
    table = tmp_path / "fidelity.csv"
    table.write_text(columns +
                     "E3_driven,onset,von_karman,False,inside,51,0.28,0.44,0.02,0.25,0.0,1.3\n"
                     "E3_driven,subsonic,von_karman,False,outside: Re,11.4,0.26,,,0.25,0.0,2.12\n")
    out = tmp_path / "strouhal.png"
    assert script("figures").main(["strouhal", str(out), str(table)]) == 0
    assert out.stat().st_size > 20_000
    older = tmp_path / "older.csv"
    older.write_text("experiment,variant,phenomenon,passed,regime,reynolds,mach,measured,stderr,"
                     "blockage\nE4,small_slow,von_karman,False,inside,60,0.2,0.2,0.01,0.1\n")
    assert script("figures").main(["strouhal", str(tmp_path / "o.png"), str(older)]) == 0


def test_points_close_on_screen_share_one_number_and_the_others_keep_theirs():
    import matplotlib.pyplot as plt
    figures = script("figures")
    fig, ax = plt.subplots(figsize=(4, 3), dpi=figures.DPI)
    ax.set(xscale="log", xlim=(10, 1000), ylim=(0, 1))
    figures.number_points(ax, [(100, 0.5, 1), (101, 0.501, 2), (20, 0.2, 3),
                               (float("nan"), 0.1, 4)])
    assert sorted(text.get_text() for text in ax.texts) == ["1,2", "3"]
    plt.close(fig)


def test_the_spectra_mark_only_the_frequency_the_criterion_accepted():
    figures = script("figures")
    street = {"check_frequency": True, "probe_frequency_hz": 0.025, "check_lift": True,
              "lift_valid": True, "lift_frequency_hz": 0.0249}
    assert figures.accepted_frequencies(street) == {"probe": 0.025, "lift": 0.0249}
    assert figures.accepted_frequencies({**street, "check_lift": False}) == {"probe": 0.025}
    assert figures.accepted_frequencies({**street, "check_frequency": False}) == {}
    assert figures.accepted_frequencies({}) == {}                 # no verdict


def test_field_pictures_share_one_symmetric_scale_and_show_no_fluid_apart(obstacle_run,
                                                                         tmp_path):
    """Two runs' vorticity on one colour scale, symmetric about 0; a node without fluid is
    grey, not the white of no vorticity; axes in metres."""
    import matplotlib.colors
    figures = script("figures")
    folder, result, fields = obstacle_run
    fig = figures.vorticity(figures.open_runs([result, result]), [fields, fields])
    limits = {image.get_clim() for ax in fig.axes for image in ax.get_images()}
    assert len(limits) == 1 and sum(next(iter(limits))) == 0
    bad = figures.VORTICITY_MAP.get_bad()
    assert not (bad == figures.VORTICITY_MAP(0.5)).all()
    assert matplotlib.colors.to_hex(bad) != "#ffffff"
    labelled = [ax for ax in fig.axes if ax.get_images()]
    assert {ax.get_xlabel() for ax in labelled} >= {"x (m)"}
    assert {ax.get_ylabel() for ax in labelled} >= {"y (m)"}
