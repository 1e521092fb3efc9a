"""The default threads on a shared machine: never much slower than one thread when other
programs keep every core busy, the count chosen by speed, and the threads used printed."""

import os
import re
import subprocess
import sys

import pytest
from conftest import SCENES

from mifluid.engine.threads import Threads

RUN = [sys.executable, "-m", "mifluid", "run", str(SCENES / "example.yaml"),
       "--set", "duration=1 s", "--force"]


def run_seconds(tmp_path, *options):
    """The wall time of the run's steps as ``mifluid run`` prints it (s), and its output."""
    done = subprocess.run([*RUN, "-o", str(tmp_path / "out.nc"), *options],
                          capture_output=True, text=True, timeout=300, check=True)
    return float(re.search(r"steps in ([\d.]+) s", done.stdout).group(1)), done.stdout


def test_the_default_threads_are_not_much_slower_than_one_on_busy_cores(tmp_path):
    """Every core busy with another program: the default (all threads, OpenMP spinning at
    each loop's end) took 0.5-10 s where one thread took 0.5 s; chosen by speed, each of three
    runs within twice the one-thread run beside it (a ratio, measured in one test; 1.0-1.3
    seen, the probes of all threads the difference)."""
    run_seconds(tmp_path, "--threads", "1")                     # compiled, cached
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
            for _ in range(os.cpu_count() or 1)]
    try:
        ratios = []
        for _ in range(3):
            default, shown = run_seconds(tmp_path)
            one, _ = run_seconds(tmp_path, "--threads", "1")
            ratios.append(default / one)
    finally:
        for process in busy:
            process.kill()
    assert max(ratios) < 2.0, ratios
    assert "thread" in shown and "chosen by speed" in shown


def test_the_count_is_chosen_by_speed_and_kept_while_it_wins():
    """A synthetic machine where all threads run four times as fast: the choice goes to them
    at the first probe and stays; where they run four times slower, it stays on one thread
    and probes ever less often."""
    for faster, expected in ((4.0, 2), (0.25, 1)):
        threads = Threads(most=2)
        probes = 0
        for _ in range(400):
            count = threads.count()
            steps = threads.limit(1000)
            probes += count != threads.current
            rate = 1000.0 * (faster if count == 2 else 1.0)
            threads.done(count, steps, steps / rate)
        assert threads.current == expected
        if expected == 1:
            assert probes <= 5                 # 25, 41, 73, 137, 265: backing off
        share = threads.steps[expected] / sum(threads.steps.values())
        assert share > 0.9


def test_a_fixed_count_is_kept_and_named():
    threads = Threads(fixed=1, most=2)
    assert not threads.adaptive and threads.limit(500) == 500
    threads.done(threads.count(), 500, 0.1)
    assert threads.used() == "on 1 thread"


@pytest.mark.parametrize("count", [2])
def test_the_result_says_which_threads_ran(tmp_path, count):
    import xarray as xr
    _, shown = run_seconds(tmp_path, "--threads", str(count))
    assert f"on {count} threads" in shown
    with xr.open_dataset(tmp_path / "out.nc") as ds:
        assert ds.attrs["threads"] == f"on {count} threads"
        assert ds.attrs["neighbour_list_rebuilds"] > 0
        assert ds.attrs["steps_per_rebuild"] == pytest.approx(
            ds.attrs["steps"] / ds.attrs["neighbour_list_rebuilds"])


@pytest.mark.parametrize("scene", ["example.yaml", "e5_moved_obstacle.yaml"])
def test_a_run_cut_into_pieces_of_any_length_is_the_same_bit_for_bit(scene):
    """The pieces a busy machine's timing cuts a run into (1-7 steps here, at random) change
    nothing: positions, energies and the work put in (summed step by step in the loop, not
    per piece) are those of the run on a fixed count, every bit."""
    import numpy as np

    from mifluid import Simulation, load_scene
    scene = load_scene(SCENES / scene, ["duration=0.3 s", "output_interval=0.05 s"])
    whole = Simulation(scene, threads=1).run(progress=False)
    cut = Simulation(scene, threads=1)
    pieces = np.random.default_rng(5)
    cut.threads.limit = lambda steps: min(steps, int(pieces.integers(1, 8)))
    cut = cut.run(progress=False)
    for name in ("x", "vx", "kinetic_energy", "potential_energy", "work_in", "group_force_x"):
        assert np.array_equal(cut[name].values, whole[name].values, equal_nan=True), name
