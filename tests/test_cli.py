"""The command line: run, check, info, help; user errors without tracebacks."""

import csv
import json
import pathlib
import subprocess
import sys

import pytest
import numpy as np
import xarray as xr

from mifluid.apps.cli import main

QUICK = ["--set", "duration=50/1050 s", "--set", "output_interval=10/1050 s"]
EXAMPLE = "config/scenes/example.yaml"


@pytest.fixture(autouse=True)
def at_root(monkeypatch, request):
    monkeypatch.chdir(request.config.rootpath)


def test_run_writes_a_complete_result(tmp_path, capsys):
    out = tmp_path / "r.nc"
    assert main(["run", EXAMPLE, "-o", str(out), *QUICK]) == 0
    shown = capsys.readouterr().out.splitlines()
    assert shown[0].endswith(" particle-steps/s), 6 frames") and "thread" in shown[1]
    with xr.open_dataset(out) as ds:
        assert ds.attrs["run_status"] == "complete" and ds.sizes["time"] == 6
    assert main(["info", str(out)]) == 0
    assert "1600 masses, 6 frames" in capsys.readouterr().out


def test_check_prints_the_stability_report(capsys):
    assert main(["check", EXAMPLE]) == 0
    text = capsys.readouterr().out
    assert "Z' = 0.19" in text and "largest stable T" in text


def test_check_names_a_temperature(capsys):
    """A thermal scene's check says which interactions carry a temperature (issue 43, item 9);
    an athermal one mentions none."""
    assert main(["check", "config/scenes/e3_street.yaml"]) == 0
    text = capsys.readouterr().out
    assert "interaction viscous: viscous between fluid–fluid, temperature kT = 1e-05 J" in text
    assert main(["check", EXAMPLE]) == 0
    assert "temperature" not in capsys.readouterr().out


def test_unstable_scene_is_refused_before_running(tmp_path, capsys):
    out = tmp_path / "r.nc"
    assert main(["run", EXAMPLE, "-o", str(out), "--set", "interactions.viscous.z=80"]) == 2
    assert "largest stable time step" in capsys.readouterr().err
    assert not out.exists()


def test_blow_up_writes_only_a_marked_partial_file(tmp_path, capsys):
    # 40 masses within 1 cm: far more simultaneous viscous contacts than the scheme tolerates
    scene = tmp_path / "cluster.yaml"
    scene.write_text("""\
dimension: 2
time_step: 1/1050 s
duration: 1 s
output_interval: 10/1050 s
box: {lower: [-1, -1], upper: [1, 1]}
groups:
  fluid:
    mass: 0.05 kg
    place: {type: random, lower: [0, 0], upper: [1 cm, 1 cm], count: 40}
    velocity_noise: 0.1 m/s
interactions:
  viscous: {type: viscous, between: [[fluid, fluid]], z: 5 N*s/m, dv0: 3.5 cm}
""")
    out = tmp_path / "r.nc"
    assert main(["run", str(scene), "-o", str(out)]) == 2          # refused up front
    assert "largest stable time step" in capsys.readouterr().err
    assert main(["run", str(scene), "-o", str(out), "--force"]) == 1
    err = capsys.readouterr().err
    assert "blow-up at step" in err and "masses involved" in err
    assert not out.exists()
    with xr.open_dataset(out.with_suffix(".failed.nc")) as ds:
        assert ds.attrs["run_status"].startswith("FAILED")
        assert bool(ds.x.notnull().all())
    assert main(["info", str(out.with_suffix(".failed.nc"))]) == 0
    assert "run status: FAILED: blow-up at step" in capsys.readouterr().out
    assert main(["analyze", str(out.with_suffix(".failed.nc"))]) == 2    # never judged
    err = capsys.readouterr().err
    assert "not judged" in err and "'FAILED: blow-up" in err
    assert not out.with_suffix(".failed.criteria.csv").exists()


def test_a_closed_pipe_ends_the_command_quietly():
    """`mifluid check SCENE | head -1`: the reader is gone before the output is written."""
    done = subprocess.Popen([sys.executable, "-m", "mifluid", "check", EXAMPLE],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    done.stdout.close()
    err = done.stderr.read().decode()
    assert done.wait() == 141 and "Traceback" not in err and "BrokenPipe" not in err


def test_bad_scene_errors_have_no_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("dimension: 2\ntime_step: 1 kg\n")
    result = subprocess.run([sys.executable, "-m", "mifluid", "check", str(bad)],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert "bad.yaml:2: time_step: unit 'kg' is a mass" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("command", ["run", "check", "info", "bench"])
def test_every_command_explains_itself(command, capsys):
    with pytest.raises(SystemExit) as caught:
        main([command, "--help"])
    assert caught.value.code == 0
    assert len(capsys.readouterr().out) > 200


def test_the_version_is_the_package_s(capsys):
    """``mifluid --version`` prints the version pyproject.toml declares."""
    import pathlib
    import tomllib
    project = tomllib.loads((pathlib.Path(__file__).resolve().parents[1] / "pyproject.toml")
                            .read_text())["project"]
    with pytest.raises(SystemExit) as caught:
        main(["--version"])
    assert caught.value.code == 0
    assert capsys.readouterr().out == f"mifluid {project['version']}\n"


def test_analyze_writes_one_row_per_criterion(tmp_path, capsys):
    out = tmp_path / "r.nc"
    assert main(["run", EXAMPLE, "-o", str(out), *QUICK]) == 0
    assert main(["fields", str(out), "-o", str(tmp_path / "f.nc"), "--smoothing", "4 cm"]) == 0
    with xr.open_dataset(tmp_path / "f.nc") as field:
        assert field.vorticity.dims == ("time", "y", "x") and field.attrs["Conventions"] == "CF-1.11"
        assert field.attrs["smoothing_length"] == pytest.approx(0.04)
    assert main(["analyze", str(out), "--until", "20 ms"]) == 0
    text = capsys.readouterr().out
    assert "kelvin_helmholtz" in text and "written:" in text
    assert any(f"medium: {state} from t =" in text
               for state in ("crystal", "glass", "liquid", "gas", "unknown"))
    rows = list(csv.DictReader((tmp_path / "r.criteria.csv").open()))
    phenomena = [row["phenomenon"] for row in rows]
    assert phenomena == ["dissipation", "curls", "laminar", "shock", "kelvin_helmholtz"]
    assert {row["passed"] for row in rows} <= {"True", "False"}
    verdicts = json.loads((tmp_path / "r.criteria.json").read_text())
    assert verdicts[2]["details"]["until_s"] == pytest.approx(0.02)


def test_analyze_names_an_unknown_group_and_unit(tmp_path, capsys):
    out = tmp_path / "r.nc"
    assert main(["run", EXAMPLE, "-o", str(out), *QUICK]) == 0
    assert main(["analyze", str(out), "--obstacle", "rock"]) == 2
    assert "unknown group(s) rock; the result has upper, lower" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["analyze", str(out), "--until", "3 parsecs"])
    assert "unknown unit" in capsys.readouterr().err
    assert not (tmp_path / "r.criteria.csv").exists()


def test_viscosity_command(tmp_path, capsys):
    prefix = tmp_path / "nu"
    assert main(["viscosity", EXAMPLE, "--group", "upper", "--particles", "600",
                 "-o", str(prefix)]) == 0
    assert "viscosity" in capsys.readouterr().out
    assert json.loads((tmp_path / "nu.json").read_text())[0]["unit"] == "m2 s-1"
    assert main(["viscosity", EXAMPLE, "--group", "nothing"]) == 2


@pytest.mark.parametrize("command", ["info", "analyze", "fields", "refine"])
def test_a_file_that_is_not_netcdf_is_named_and_refused(command, tmp_path, capsys):
    text = tmp_path / "notes.nc"
    text.write_text("not a result\n")
    extra = [] if command in ("info", "analyze") else ["-o", str(tmp_path / "out.nc")]
    assert main([command, str(text), *extra]) == 2
    error = capsys.readouterr().err
    assert error.startswith("error: ") and str(text) in error and "Traceback" not in error


def test_a_program_error_is_not_turned_into_a_user_error(monkeypatch):
    """Only the project's own error types become messages; a bug keeps its traceback."""
    from mifluid.io import trajectory
    monkeypatch.setattr(trajectory, "describe", lambda path: [][1])
    with pytest.raises(IndexError):
        main(["info", EXAMPLE])


def test_bench_names_the_cpu_and_writes_every_rate(tmp_path, capsys):
    """The benchmark table says which CPU and vector instructions it ran on, and its CSV has a
    row per code and thread count with the ratios (speed itself is not asserted)."""
    import csv
    out = tmp_path / "bench.csv"
    main(["bench", "--sizes", "200", "--threads", "1", "2", "--seconds", "0.2", "--no-lammps",
          "--scenes", "-o", str(out)])
    printed = capsys.readouterr().out
    assert "CPU: " in printed and "vector instructions" in printed
    rows = list(csv.DictReader(out.open()))
    assert [(r["code"], r["threads"]) for r in rows] == [("mifluid", "1"), ("mifluid", "2"),
                                                         ("numpy-all-pairs", "1")]
    assert all(float(r["steps_per_s"]) > 0 and r["vector_instructions"] for r in rows)
    assert float(rows[0]["ratio_to_one_thread"]) == 1.0


def test_bench_times_the_workflow_s_scenes_on_both_engines(tmp_path, capsys):
    """The held jet of E4_steady_jet as the quick profile runs it, on mifluid and on LAMMPS
    (its deck), against the bench system, and where its step goes."""
    import csv

    from mifluid.study.lammps_ref import available
    if not available():
        pytest.skip("LAMMPS is not installed (the test extras)")
    out = tmp_path / "bench.csv"
    assert main(["bench", "--sizes", "6000", "--threads", "1", "--seconds", "0.5",
                 "--scenes", "jet", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    rows = {(r["code"], r["scene"]): r for r in csv.DictReader(out.open())}
    assert set(rows) == {("mifluid", "bench"), ("lammps", "bench"), ("mifluid", "jet"),
                         ("lammps", "jet")}
    jet = rows["mifluid", "jet"]
    assert int(jet["n"]) == 9940 and float(jet["ratio_to_lammps"]) > 0
    assert float(jet["ratio_to_bench"]) == pytest.approx(
        float(jet["particle_steps_per_s"]) / float(rows["mifluid", "bench"]["particle_steps_per_s"]))
    costs = list(csv.DictReader((tmp_path / "bench_costs.csv").open()))
    assert [(c["scene"], c["threads"]) for c in costs] == [("jet", "1")]
    parts = ("pairs", "random force", "list rebuilds", "held flows", "bands", "forcing passes",
             "output")
    assert all(float(costs[0][part]) >= 0 for part in parts)
    assert float(costs[0]["random force"]) == float(costs[0]["bands"]) == 0   # none here
    total = sum(float(costs[0][part]) for part in (*parts, "integration", "other"))
    assert total >= float(costs[0]["step"]) * (1 - 1e-9)       # other: what is left, or 0
    assert "jet on 1 thread(s): a step" in printed and "held flows" in printed


def test_run_prints_a_thermo_line_and_changes_nothing(tmp_path, capsys):
    """`run --thermo 10`: a header and a line every 10 steps (step, time, energies, work,
    particle-steps/s), and the same result, bit for bit, as without it."""
    plain, thermo = tmp_path / "plain.nc", tmp_path / "thermo.nc"
    assert main(["run", EXAMPLE, "-o", str(plain), "--threads", "1", *QUICK]) == 0
    capsys.readouterr()
    assert main(["run", EXAMPLE, "-o", str(thermo), "--threads", "1", *QUICK,
                 "--thermo", "10"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["step", "time_s", "kinetic_J", "potential_J", "total_J",
                                "work_in_J", "particle_steps_per_s", "rebuilds",
                                "steps_per_rebuild"]
    rows = [line.split() for line in lines[1:] if line.split()[0].isdigit()]
    assert [int(r[0]) for r in rows] == [0, 10, 20, 30, 40, 50]
    builds = [int(r[7]) for r in rows]
    assert builds == sorted(builds) and builds[-1] >= 1
    assert all(float(r[8]) == pytest.approx(10 / (b - a) if b > a else float("inf"), rel=1e-3)
               for r, a, b in zip(rows[1:], builds, builds[1:]))
    assert all(float(r[4]) == pytest.approx(float(r[2]) + float(r[3]), rel=1e-5) for r in rows)
    with xr.open_dataset(plain) as a, xr.open_dataset(thermo) as b:
        assert np.array_equal(a.x.values, b.x.values) and np.array_equal(a.vx.values, b.vx.values)


def test_a_closed_pipe_on_the_thermo_lines_does_not_stop_the_run(tmp_path):
    """`mifluid run SCENE --thermo 10 | head -2` (issue 43, item 3): the reader goes after two
    lines; the run goes on to a complete result, exits 0 and says on stderr why the lines
    stopped (it was killed by SIGPIPE, silently, with no result)."""
    out = tmp_path / "piped.nc"
    command = (f"{sys.executable} -m mifluid run {EXAMPLE} -o {out} --threads 1 "
               f"--set 'duration=200/1050 s' --set 'output_interval=50/1050 s' --thermo 10 "
               f"| head -2")
    done = subprocess.run(["bash", "-o", "pipefail", "-c", command], capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert len(done.stdout.splitlines()) == 2 and "Traceback" not in done.stderr
    assert "reader has gone" in done.stderr
    with xr.open_dataset(out) as result:
        assert result.attrs["run_status"] == "complete" and result.sizes["time"] == 5


def test_info_on_a_fields_file_says_what_it_is(tmp_path, capsys):
    """`mifluid info` on a file of `mifluid fields` (issue 43, item 9): a mifluid file that is
    not a run's result, named by its title, not "written by another program?"."""
    result, fields = tmp_path / "r.nc", tmp_path / "f.nc"
    assert main(["run", EXAMPLE, "-o", str(result), "--threads", "1", *QUICK]) == 0
    assert main(["fields", str(result), "-o", str(fields)]) == 0
    capsys.readouterr()
    assert main(["info", str(fields)]) == 2
    err = capsys.readouterr().err
    assert "a mifluid file, but not a run's result: 'velocity field from particles'" in err
    assert "another program" not in err


def test_the_help_names_the_workflow_one_figure_and_the_cluster_profile(capsys):
    """`mifluid --help` (issue 43, item 9): how to run the workflow, reproduce one figure and
    use the cluster profile, each target and profile one that exists."""
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    assert "snakemake --cores 2 " in text and "--workflow-profile workflow/profiles/slurm" in text
    assert (pathlib.Path("workflow/profiles/slurm")).is_dir()
    figure = next(line.split()[3] for line in text.splitlines() if "one figure" in line)
    assert figure.startswith("results/figures/E3_street/") and figure.endswith(".png")


def test_the_lammps_help_and_the_run_summary_say_what_is_true(tmp_path, capsys):
    """`mifluid lammps --help` says a viscous pair runs dpd/ext/tstat at its temperature (a
    thermal scene's deck writes it), and a run's speed line says it includes the kernels'
    compilation (issue 43, item 9)."""
    with pytest.raises(SystemExit):
        main(["lammps", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "dpd/ext/tstat for viscous pairs at their temperature" in text
    assert "zero temperature" not in text
    assert main(["run", EXAMPLE, "-o", str(tmp_path / "r.nc"), "--threads", "1", *QUICK]) == 0
    assert "the time includes the kernels' compilation on a first run" in capsys.readouterr().out
