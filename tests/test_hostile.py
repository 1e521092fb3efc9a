"""Hostile input and faults (issue 15): every refusal a located one-line message, exit 2,
nothing lost, nothing hung. Each case is a command line a careful user could type."""

import os
import shutil
import subprocess
import sys

import pytest

from mifluid.apps.cli import main
from mifluid.scene import SceneError, load_scene

LAUGHS = "name: bomb\na: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{b}: &{b} [{', '.join([f'*{a}'] * 10)}]\n" for a, b in zip("abcdefgh", "bcdefghi"))


def _refused(argv, capsys):
    """The command exits 2 with a one-line error (per problem) and no traceback."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "Traceback" not in err
    return err


def test_nested_aliases_are_refused_at_once(tmp_path):
    """A 1 KB "billion laughs" document (10⁹ nodes once expanded) is refused in seconds, in a
    child process so that a hang would fail the test rather than the suite."""
    scene = tmp_path / "laughs.yaml"
    scene.write_text(LAUGHS)
    done = subprocess.run([sys.executable, "-m", "mifluid", "check", str(scene)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert "expands to more than 1,000,000 YAML nodes" in done.stderr


def test_an_anchor_that_a_scene_reuses_is_still_welcome(tmp_path, scenes):
    text = (scenes / "example.yaml").read_text()
    pairs = "[[upper, upper], [upper, lower], [lower, lower]]"
    assert text.count(f"between: {pairs}") == 2
    text = text.replace(f"between: {pairs}", f"between: &fluid {pairs}", 1)
    text = text.replace(f"between: {pairs}", "between: *fluid", 1)
    (tmp_path / "anchored.yaml").write_text(text)
    assert load_scene(tmp_path / "anchored.yaml") == load_scene(scenes / "example.yaml")


def test_a_key_given_twice_is_refused_with_both_lines(tmp_path, capsys):
    scene = tmp_path / "twice.yaml"
    scene.write_text("name: twice\ndimension: 2\ngroups:\n  fluid: {mass: 1 kg}\n"
                     "  fluid: {mass: 2 kg}\n")
    with pytest.raises(SceneError) as raised:
        load_scene(scene)
    assert str(raised.value) == (f"{scene}:5: key 'fluid' is given twice (also on line 4); YAML "
                                 f"would keep the last without a word")
    _refused(["check", str(scene)], capsys)


def test_a_run_never_writes_over_its_scene_or_into_a_folder(tmp_path, scenes, capsys):
    scene = tmp_path / "scene.yaml"
    text = (scenes / "example.yaml").read_text()
    scene.write_text(text)
    err = _refused(["run", str(scene), "-o", str(scene)], capsys)
    assert "is the input" in err and scene.read_text() == text
    err = _refused(["run", str(scene), "-o", str(tmp_path)], capsys)
    assert err == f"error: {tmp_path}: is a folder; give a file name to write the result to\n"


@pytest.mark.parametrize("argv, message", [
    (["fields", "R.nc", "-o", "F.nc", "--spacing", "0"], "argument --spacing: must be positive"),
    (["fields", "R.nc", "-o", "F.nc", "--spacing", "-1 m"], "argument --spacing: must be positive"),
    (["fields", "R.nc", "-o", "F.nc", "--smoothing", "0 m"],
     "argument --smoothing: must be positive"),
    (["render", "P.nc", "-o", "P.png", "--oversample", "-3"],
     "argument --oversample: must be at least 1, got -3"),
    (["refine", "R.nc", "-o", "P.nc", "--resolution", "0"],
     "argument --resolution: must be at least 2, got 0"),
    (["refine", "R.nc", "-o", "P.nc", "--rate", "0 Hz"], "argument --rate: must be positive"),
    (["bench", "--sizes", "0"], "argument --sizes: must be at least 16, got 0"),
    (["viscosity", "S.yaml", "--group", "g", "--particles", "-5"],
     "argument --particles: must be at least 16, got -5"),
    (["run", "S.yaml", "-o", "R.nc", "--threads", "0"], "argument --threads: must be at least 1"),
    (["run", "S.yaml", "-o", "R.nc", "--threads", "two"],
     "argument --threads: not a whole number: 'two'")])
def test_an_option_out_of_range_is_named_before_anything_runs(argv, message, capsys):
    with pytest.raises(SystemExit) as stopped:
        main(argv)
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize("argv", [
    ["run", "config/scenes/example.yaml", "-o", "{out}", "--threads", "{many}"],
    ["continue", "{result}", "-o", "{out}", "--for", "0.1 s", "--threads", "{many}"],
    ["characterize", "config/scenes/example.yaml", "--group", "upper", "--length", "0.1 m",
     "--speed", "0.1 m/s", "--threads", "{many}"],
    ["bench", "--sizes", "1000", "--threads", "1", "{many}", "--seconds", "0.1"]])
def test_more_threads_than_the_machine_has_are_refused_by_name(argv, tmp_path, results,
                                                               capsys):
    """Beyond the cores numba may use: a named refusal before any work, not numba's
    traceback."""
    from mifluid.jit import numba
    many = str(numba.config.NUMBA_NUM_THREADS + 1)
    words = [w.format(out=tmp_path / "out.nc", result=results / "good.nc", many=many)
             for w in argv]
    assert main(words) == 2
    err = capsys.readouterr().err
    assert f"threads: {many} asked; this machine lets numba use 1 to" in err
    assert "Traceback" not in err and not (tmp_path / "out.nc").exists()


@pytest.mark.parametrize("argv", [
    ["export", "{result}", "--format", "vtu", "-o", "{bad}/frames"],
    ["export", "{result}", "--format", "extxyz", "-o", "{bad}/r.extxyz"],
    ["fields", "{result}", "-o", "{bad}/f.nc"],
    ["analyze", "{result}", "-o", "{bad}/criteria"],
    ["characterize", "config/scenes/example.yaml", "--group", "upper", "--length", "0.1 m",
     "--speed", "0.1 m/s", "-o", "{bad}/regime"],
    ["viscosity", "config/scenes/example.yaml", "--group", "upper", "-o", "{bad}/nu"],
    ["bench", "--sizes", "1000", "--no-lammps", "-o", "{bad}/bench.csv"],
    ["lammps", "config/scenes/example.yaml", "-o", "{bad}"]])
def test_every_command_checks_where_it_writes_before_working(argv, tmp_path, results, capsys,
                                                              monkeypatch):
    """An output under a file (a folder that cannot be made): named before any work (the
    command itself is never called), whatever the command."""
    from mifluid.apps import cli
    bad = tmp_path / "a_file"
    bad.write_text("not a folder")
    monkeypatch.setattr(cli, f"_{argv[0]}", lambda args: pytest.fail("the command ran"))
    assert main([w.format(result=results / "good.nc", bad=bad) for w in argv]) == 2
    err = capsys.readouterr().err
    assert f"cannot write in {bad}" in err or f"{bad}: is a file" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("value, message", [
    ("[1, ", "'[1, ' is not a YAML value: expected the node content"),
    ("!!python/object:os.system x", "could not determine a constructor for the tag")])
def test_a_set_value_that_is_not_plain_yaml_is_named(value, message, scenes, capsys):
    err = _refused(["check", str(scenes / "example.yaml"), "--set", f"duration={value}"], capsys)
    assert "--set duration: " in err and message in err


def test_deeply_nested_yaml_is_refused(tmp_path, capsys):
    scene = tmp_path / "deep.yaml"
    scene.write_text("name: deep\nx: " + "[" * 5000 + "]" * 5000 + "\n")
    err = _refused(["check", str(scene)], capsys)
    assert err.endswith(f"{scene}: nested too deeply to be a scene\n")


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A short result, the same truncated, a NetCDF of another program, a refused run's result."""
    import numpy as np
    import xarray as xr

    from mifluid.engine.runs import run_to_file
    folder = tmp_path_factory.mktemp("results")
    scene = load_scene("config/scenes/example.yaml", ["duration=0.05 s"])
    good = run_to_file(scene, folder / "good.nc", progress=False).path
    (folder / "truncated.nc").write_bytes(good.read_bytes()[:20_000])
    xr.Dataset({"t": ("x", np.arange(3.0))}).to_netcdf(folder / "foreign.nc")
    unstable = load_scene("config/scenes/example.yaml", ["interactions.viscous.z=8000"])
    run_to_file(unstable, folder / "refused.nc", keep_failures=True)
    return folder


@pytest.mark.parametrize("command", ["info", "analyze", "fields", "refine"])
@pytest.mark.parametrize("name, message", [
    ("truncated", "not a NetCDF file that can be read"),
    ("foreign", "not a mifluid result (no run_status or scene attribute"),
    ("missing", "no such file")])
def test_a_result_that_is_not_ours_or_is_damaged_is_refused_by_name(command, name, message,
                                                                     results, capsys):
    path = results / f"{name}.nc"
    extra = ["-o", str(results / "out.nc")] if command in ("fields", "refine") else []
    err = _refused([command, str(path), *extra], capsys)
    assert str(path) in err and message in err and not (results / "out.nc").exists()


def test_a_refused_run_s_result_says_how_it_ended(results, capsys):
    assert main(["info", str(results / "refused.nc")]) == 0
    assert "no frames: REFUSED: " in capsys.readouterr().out
    err = _refused(["analyze", str(results / "refused.nc")], capsys)
    assert "no frames to work on (REFUSED: " in err


@pytest.mark.parametrize("name", ["SIGTERM", "SIGHUP", "SIGQUIT", "SIGUSR1", "SIGUSR2",
                                  "SIGALRM"])
def test_a_terminating_signal_while_writing_leaves_no_temporary(tmp_path, name):
    """Each signal whose default ends the process (a closing terminal's SIGHUP among them)
    stops the write and leaves nothing, then its handler is restored."""
    import os
    import signal

    from mifluid.io.atomic import Terminated, terminate_like_ctrl_c, write_atomically
    number = getattr(signal, name)
    before = signal.getsignal(number)

    def write(temporary):
        temporary.write_text("half")
        os.kill(os.getpid(), number)
    with pytest.raises(Terminated) as stopped, terminate_like_ctrl_c():
        write_atomically(tmp_path / "out.nc", write)
    assert stopped.value.signum == number and str(stopped.value) == name
    assert list(tmp_path.iterdir()) == []
    assert signal.getsignal(number) is before                     # restored


def test_a_terminating_signal_dropped_by_a_callback_still_stops_the_run():
    """numba's compiler calls back into Python from C, where an exception is printed and
    dropped: the signal raised there must still stop the run at the next safe point (a frame)
    or at the end of the block, never be lost."""
    import signal
    from mifluid.io.atomic import Terminated, raise_swallowed_termination, terminate_like_ctrl_c
    raise_swallowed_termination()                          # nothing caught: nothing raised
    with pytest.raises(Terminated) as stopped, terminate_like_ctrl_c():
        try:                                               # a C callback drops the exception
            os.kill(os.getpid(), signal.SIGTERM)
        except Terminated:
            pass
        with pytest.raises(Terminated):
            raise_swallowed_termination()                  # at the next frame
    assert stopped.value.signum == signal.SIGTERM          # and at the block's end
    raise_swallowed_termination()                          # forgotten once the block is left


def test_sigterm_stops_a_run_with_nothing_written(tmp_path, scenes):
    import signal
    import time
    out = tmp_path / "out.nc"
    child = subprocess.Popen([sys.executable, "-m", "mifluid", "run",
                              str(scenes / "example.yaml"), "-o", str(out), "--threads", "1",
                              "--set", "duration=600 s"], stderr=subprocess.PIPE, text=True)
    time.sleep(15)                   # compiled and stepping
    child.send_signal(signal.SIGTERM)
    _, err = child.communicate(timeout=120)
    assert child.returncode == 143 and "terminated (SIGTERM): nothing was written" in err
    assert list(tmp_path.iterdir()) == []


def test_temporaries_of_dead_processes_are_cleaned(tmp_path):
    from mifluid.io.atomic import write_text
    alive = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        dead = tmp_path / ".out.tmp-999999999.txt"
        busy = tmp_path / f".out.tmp-{alive.pid}.txt"
        other = tmp_path / ".other.tmp-999999999.txt"
        for path in (dead, busy, other):
            path.write_text("half")
        write_text("whole", tmp_path / "out.txt")
        assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
            [busy.name, other.name, "out.txt"])
    finally:
        alive.kill()


def test_an_absurd_value_is_refused_with_its_key(scenes, capsys):
    err = _refused(["run", str(scenes / "example.yaml"), "-o", "never.nc",
                    "--set", "interactions.pressure.k=1e308"], capsys)
    assert ("interactions.pressure.k: '1e308' is beyond any physical value (1e-30 to 1e+30 "
            "N/m): check the units") in err
    err = _refused(["check", str(scenes / "example.yaml"), "--set", "time_step=1e-300 s"], capsys)
    assert "time_step: '1e-300 s' is beyond any physical value" in err


def test_a_huge_stiffness_within_range_gets_its_stable_step(scenes, capsys):
    err = _refused(["run", str(scenes / "example.yaml"), "-o", "never.nc",
                    "--set", "interactions.pressure.k=1e29"], capsys)
    assert "largest stable time step 1e-15 s" in err and "ARPACK" not in err


def test_a_step_count_beyond_any_run_is_refused(scenes, capsys):
    err = _refused(["check", str(scenes / "example.yaml"), "--set", "time_step=1e-10 s",
                    "--set", "duration=1e25 s"], capsys)
    assert "duration: duration / time_step = 1e+35 steps, more than 1e+12" in err


@pytest.mark.parametrize("override, message", [
    ("groups.medium.place.count=1000000000", "groups.medium.place: 1e+09 masses (medium: 1e+09)"),
    ("groups.medium.place.count=3000", None),                         # 3,000 masses: fine
    ("groups.jet.place.spacing=0.00001 m", "groups.jet.place: 2.36e+09 masses (jet: 2.36e+09)")])
def test_a_scene_larger_than_the_machine_is_refused_before_allocating(override, message, scenes,
                                                                     capsys):
    argv = ["check", str(scenes / "e4_jet.yaml"), "--set", override]
    if message is None:
        assert main(argv) == 0
        return
    err = _refused(argv, capsys)
    assert message in err and "more than this machine's" in err and "GiB of memory" in err


@pytest.mark.parametrize("command, option, message", [
    ("fields", ["--smoothing", "1e-7 m"], "a grid of 2e+07 × 2e+07 nodes × 2 frames needs"),
    ("refine", ["--resolution", "1000000"], "a surface of 1e+12 phyxels with")])
def test_a_grid_larger_than_the_machine_is_refused_before_allocating(command, option, message,
                                                                    results, capsys):
    err = _refused([command, str(results / "good.nc"), "-o", str(results / "big.nc"), *option],
                   capsys)
    assert message in err and "more than this machine's" in err


def _with_file_size_limit(limit):
    """preexec_fn: files of at most ``limit`` bytes (writes beyond fail with EFBIG)."""
    def apply():
        import resource
        import signal
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def _compile_first(command, tmp_path):
    """Run ``command`` for two steps without a file-size limit: numba's cache files, written
    when a kernel is first compiled, are larger than the limits these tests set."""
    done = subprocess.run([*command, "-o", str(tmp_path / "warm" / "out.nc"), "--set",
                           "duration=0.002"], capture_output=True, timeout=300)
    assert done.returncode in (0, 1), done.stderr          # 1: a scene made to blow up
    shutil.rmtree(tmp_path / "warm")


def test_a_result_the_disk_refuses_is_named_and_leaves_nothing(tmp_path, scenes):
    out = tmp_path / "out.nc"
    command = [sys.executable, "-m", "mifluid", "run", str(scenes / "example.yaml"),
               "--threads", "1"]
    _compile_first(command, tmp_path)
    done = subprocess.run([*command, "-o", str(out), "--set", "duration=0.2 s"],
                          capture_output=True, text=True, timeout=300,
                          preexec_fn=_with_file_size_limit(50_000))
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"error: {out}: could not be written (")
    assert "a file-size limit of 50,000 bytes (ulimit -f)" in done.stderr     # the reason
    assert "Traceback" not in done.stderr and list(tmp_path.iterdir()) == []


def test_frames_that_cannot_be_written_stop_the_run_before_its_blow_up(tmp_path):
    """Frames are streamed: the first one the disk refuses stops the run there, named, and
    leaves nothing (the run would have blown up later and lost them all)."""
    import yaml
    scene = tmp_path / "cluster.yaml"
    scene.write_text(yaml.safe_dump({
        "name": "cluster", "dimension": 2, "time_step": 1 / 1050, "duration": 1.0,
        "output_interval": 10 / 1050, "box": {"lower": [-1, -1], "upper": [1, 1]},
        "groups": {"fluid": {"mass": 0.05, "velocity_noise": 0.1, "place": {
            "type": "random", "lower": [0, 0], "upper": [0.01, 0.01], "count": 40}}},
        "interactions": {"v": {"type": "viscous", "between": [["fluid", "fluid"]], "z": 5.0,
                               "dv0": 0.035}}}))
    command = [sys.executable, "-m", "mifluid", "run", str(scene), "--force", "--threads", "1"]
    _compile_first(command, tmp_path)
    done = subprocess.run([*command, "-o", str(tmp_path / "out.nc")], capture_output=True,
                          text=True, timeout=300, preexec_fn=_with_file_size_limit(2_000))
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"error: {tmp_path / 'out.nc'}: could not be written (frame ")
    assert "file-size limit" in done.stderr or "File too large" in done.stderr
    assert "Traceback" not in done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cluster.yaml"]


def test_a_binary_scene_is_refused_by_name(tmp_path, results, capsys):
    scene = tmp_path / "binary.yaml"
    scene.write_bytes((results / "good.nc").read_bytes()[:3000])
    err = _refused(["check", str(scene)], capsys)
    assert err.endswith(f"{scene}: not a text file (a scene is YAML in UTF-8)\n")


@pytest.mark.parametrize("content, message", [
    (b"", "not a NetCDF file that can be read ([Errno -51] NetCDF: Unknown file format"),
    (b"hello\n", "not a NetCDF file that can be read ([Errno -51] NetCDF: Unknown file format"),
    (None, "is a folder, not a result file")])
def test_an_empty_text_or_folder_result_is_refused_in_one_line(content, message, tmp_path,
                                                               capsys):
    path = tmp_path / "result.nc"
    path.mkdir() if content is None else path.write_bytes(content)
    err = _refused(["info", str(path)], capsys)
    assert err.startswith(f"error: {path}: {message}") and err.count("\n") == 1


def test_a_damaged_gesture_is_named_at_its_key(tmp_path, results, scenes, capsys):
    gesture = tmp_path / "hand.nc"
    gesture.write_bytes((results / "good.nc").read_bytes()[:3000])
    err = _refused(["check", str(scenes / "e5_thurible.yaml"), "--set",
                    f"groups.pivot.path={{type: gesture, file: {gesture}}}"], capsys)
    assert f"groups.pivot.path.file: {gesture}: cannot be read as a gesture (" in err


def test_an_unwritable_folder_is_refused_before_the_run(tmp_path, scenes, capsys, monkeypatch):
    """The suite runs as root, whom permissions do not stop, so the folder's answer to
    os.access is what this test sets: the run must not start (no kernel is compiled)."""
    import os

    import mifluid.engine.simulation as simulation
    folder = tmp_path / "read-only"
    folder.mkdir()
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: False if str(p) == str(folder)
                        else real(p, mode))
    monkeypatch.setattr(simulation.Simulation, "__init__", lambda *a, **k: pytest.fail("ran"))
    err = _refused(["run", str(scenes / "example.yaml"), "-o", str(folder / "deep" / "out.nc")],
                   capsys)
    assert err == (f"error: {folder / 'deep' / 'out.nc'}: cannot write in {folder} (not a "
                   f"writable folder)\n")


@pytest.mark.parametrize("name, message", [
    ("truncated", "not a NetCDF file that can be read"), ("missing", "no such file"),
    ("foreign", "no presence field (write one with mifluid refine)")])
def test_render_refuses_a_damaged_or_foreign_presence_file(name, message, results, capsys):
    path = results / f"{name}.nc"
    err = _refused(["render", str(path), "-o", str(results / "image.png")], capsys)
    assert str(path) in err and message in err and not (results / "image.png").exists()


def test_a_signal_during_a_file_write_acts_after_it():
    """Ctrl-C inside signals_deferred is held until the block ends, then raised."""
    import os
    import signal
    import time

    from mifluid.io.atomic import signals_deferred
    done = []
    # Python's own Ctrl-C handler, whatever the runner was started with (a job started with
    # & in a script ignores SIGINT, and so then does Python)
    runner = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            with signals_deferred():
                os.kill(os.getpid(), signal.SIGINT)
                for _ in range(50):        # the handler has run by now, had it not been held
                    time.sleep(0.01)       # (a numba thread may take the signal: the main
                done.append(True)          # thread runs the handler at its next check)
        assert done == [True]
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, runner)
