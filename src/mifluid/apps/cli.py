"""The ``mifluid`` command line: run, check, info, fields, analyze, viscosity, bench, play,
refine, render.

User mistakes (a bad scene, a missing file, an unstable time step) end with a
one-paragraph message and exit status 2; a blow-up during a run with status 1.
"""

import argparse
import json
import pathlib
import sys
import time

import numpy as np

from .. import __version__
from ..errors import MifluidError, ResultError, UsageError
from ..io import trajectory
from ..io.export import FORMATS as EXPORT_FORMATS
from ..scene import SceneError

BENCH_CSV = pathlib.Path("results/benchmark.csv")
FINAL_FRAME_HELP = ("record the last step as a frame too when it falls between frames (frames "
                    "are otherwise evenly spaced: every output_interval in whole steps, from "
                    "the scene's start)")

DESCRIPTION = """\
mifluid simulates mass-interaction (CORDIS-ANIMA) particle fluids: masses in
linear visco-elastic, thresholded elastic (buffer), thresholded viscous and
visco-elastic buffer interactions, integrated with
X(n+1) = 2 X(n) - X(n-1) + T^2 F(n) / m. Scenes are YAML files (see
docs/scenes.md and config/scenes/); results are CF-1.11 NetCDF trajectories.
"""

EPILOG = """\
examples:
  mifluid check config/scenes/example.yaml
  mifluid run config/scenes/example.yaml -o results/example.nc
  mifluid run config/scenes/example.yaml -o out.nc --set interactions.viscous.z=2.5
  mifluid info results/example.nc
  mifluid continue results/example.nc --for '2 s' -o results/rest.nc
  mifluid join results/example.nc results/rest.nc -o results/longer.nc
  mifluid fields results/example.nc -o results/example.fields.nc
  mifluid analyze results/example.nc
  mifluid analyze results/jets.nc --layers upper lower --until '1 s'
  mifluid viscosity config/scenes/example.yaml --group upper
  mifluid bench --sizes 1000 5000
  mifluid play config/scenes/e5_moved_obstacle.yaml --record results/my_gesture.csv
  mifluid run results/my_gesture.yaml -o results/replay.nc
  mifluid refine results/example.nc -o results/example.presence.nc --preset rain
  mifluid render results/example.presence.nc -o results/example.mp4

the minimal-model workflow (Snakemake, from the project's folder; README.md):
  snakemake --cores 2                                  # the quick profile: tables, figures
  snakemake --cores 2 results/figures/E3_street/vorticity.png   # one figure and what it needs
  snakemake --cores 2 --config profile=full            # paper-scale runs
  snakemake --workflow-profile workflow/profiles/slurm --config profile=full   # a cluster
"""


def _parser():
    parser = argparse.ArgumentParser(prog="mifluid", description=DESCRIPTION, epilog=EPILOG,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"mifluid {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def scene_args(p):
        p.add_argument("scene", type=pathlib.Path, help="scene file (YAML)")
        p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                       help="override a scene value before validation, e.g. "
                            "interactions.viscous.z=2.5 or duration='3 s' (repeatable)")

    run = sub.add_parser("run", help="simulate a scene and write its trajectories to NetCDF",
                         description="Validate SCENE, check that its time step can be stable, "
                         "simulate it and write every mass's trajectory to OUT (CF-1.11 "
                         "trajectory NetCDF, written atomically: OUT appears only when complete). "
                         "A blow-up stops the run with the step, the time and the masses involved; "
                         "the frames before it go to OUT.failed.nc, marked as failed.")
    scene_args(run)
    run.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc",
                     help="result file to write")
    run.add_argument("--threads", type=_count(1), default=None, help="numba threads (default: all cores)")
    run.add_argument("--thermo", type=_count(1), default=None, metavar="STEPS",
                     help="print a LAMMPS-like thermo line every STEPS steps: step, time, "
                     "kinetic, potential and total energy, work put in, particle-steps/s")
    run.add_argument("--force", action="store_true",
                     help="run even if the stability analysis predicts an unstable time step "
                          "(for studying blow-ups; the run still stops at one)")
    run.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                     help="progress bar (default: only on a terminal)")
    run.add_argument("--final-frame", action="store_true", help=FINAL_FRAME_HELP)

    going_on = sub.add_parser(
        "continue", help="continue a complete run from its last step, exactly",
        description="Go on simulating RESULT's scene from its last step for DURATION and write "
        "the new frames to OUT: the numbers and the frames' times are those the run would "
        "have given had it been longer, bit for bit (the first frame is RESULT's last where "
        "that was its last step). Not for scenes with sources or the verlet integrator.")
    going_on.add_argument("result", type=pathlib.Path, help="complete result of mifluid run")
    going_on.add_argument("--for", dest="duration", type=_quantity("time", positive=True),
                          required=True, help="how much longer to simulate, e.g. '2 s'")
    going_on.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc")
    going_on.add_argument("--threads", type=_count(1), default=None, help="numba threads")
    going_on.add_argument("--final-frame", action="store_true", help=FINAL_FRAME_HELP)

    join = sub.add_parser(
        "join", help="join a run and its continuation into one result",
        description="Write to OUT the one result of RESULT and REST, its continuation "
        "(mifluid continue RESULT): RESULT's frames, then REST's, with REST's end and the "
        "scene's duration the whole: the file a run of the whole duration writes, bit for "
        "bit, but for the threads and the history line. REST must begin with RESULT's last "
        "frame at its last step (a run that ended on a frame), else nothing is written.")
    join.add_argument("result", type=pathlib.Path, help="complete result of mifluid run")
    join.add_argument("rest", type=pathlib.Path, help="its continuation (mifluid continue)")
    join.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc")

    check = sub.add_parser("check", help="validate a scene and print its stability report",
                           description="Validate SCENE (every mistake with its line) and print "
                           "the masses, interactions and the explicit scheme's stability margins: "
                           "K' = k T^2/m and Z' = z T/m per pair, the number of simultaneous "
                           "contacts that can go unstable, and the largest stable time step of "
                           "the initial configuration. Exit status 0 if it can run, 2 if not.")
    scene_args(check)

    info = sub.add_parser("info", help="summarise a result file",
                          description="Print what a mifluid NetCDF result holds: masses, frames, "
                          "times, groups, energies, variables with their units, the code version.")
    info.add_argument("result", type=pathlib.Path, help="NetCDF file written by mifluid run")

    export = sub.add_parser(
        "export", help="write a result for other particle tools: gsd, lammps-dump, extxyz, "
        "vtu, vtk",
        description="Write RESULT's frames (the masses that exist in each, with index, group, "
        "mass, position, velocity and the group's contact size as diameter or radius, SI "
        "units) as GSD (HOOMD-blue, OVITO; types are the group names), a LAMMPS text dump "
        "(OVITO, VMD; ASE reads it with units='si'; type = group number + 1), extended XYZ "
        "(ASE, OVITO: a species per group, masses and momenta as ASE names them, a group "
        "column with the names), a folder of VTK XML frames with a frames.pvd collection "
        "(ParaView) or of legacy VTK files with a frames.vtk.series index, atomically. gsd "
        "needs the export extra: pip install 'mifluid[export]'.",
        epilog="examples:\n  mifluid export results/example.nc --format gsd\n"
               "  mifluid export results/example.nc --format vtu -o example_vtu",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    export.add_argument("result", type=pathlib.Path, help="NetCDF file written by mifluid run")
    export.add_argument("--format", required=True, choices=list(EXPORT_FORMATS))
    export.add_argument("-o", "--output", type=pathlib.Path, default=None,
                        help="file (a folder for vtu and vtk) to write (default: RESULT with "
                             "the format's suffix: .gsd, .dump, .extxyz, _vtu, _vtk)")

    deck = sub.add_parser(
        "lammps", help="write a scene as a LAMMPS data file and input deck (to run with MPI)",
        description="Write DIR/scene.data (the scene's initial masses) and DIR/in.mifluid (the "
        "same model: harmonic/cut for buffers, dpd/ext/tstat for viscous pairs at their "
        "temperature (LAMMPS's own random numbers), fix nve, fix gravity) that run the scene "
        "in LAMMPS, e.g. on many ranks: cd DIR && mpirun -np 2 lmp -in in.mifluid; read its "
        "trajectory.dump back with mifluid import. A held mean velocity or a refreshing band "
        "(forcing) runs as fix addforce, its nearest equivalent, named in the deck and in the "
        "imported result (lammps_approximations). What LAMMPS cannot reproduce (sources, "
        "driven groups, links, masses removed at open sides, other integrators) is refused by "
        "name.",
        epilog="example:\n  mifluid lammps config/scenes/example.yaml -o lammps_run\n"
               "  (cd lammps_run && mpirun -np 2 lmp -in in.mifluid)\n"
               "  mifluid import lammps_run/trajectory.dump --scene config/scenes/example.yaml "
               "-o example_lammps.nc",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    scene_args(deck)
    deck.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="DIR")
    imported = sub.add_parser(
        "import", help="read a LAMMPS dump of an exported scene back as a mifluid result",
        description="Turn DUMP, written by the deck of mifluid lammps, into a mifluid NetCDF "
        "result of SCENE (the same scene and --set overrides): positions, the velocities "
        "(X(n) - X(n-1)) / T, energies and group forces at each frame, so that mifluid analyze "
        "and the workflow read a LAMMPS run. The momentum exchanges, which need every step, "
        "are missing (NaN). The deck's scene.yaml records the scene it was written from: a "
        "scene that differs (another --set) is refused, each difference named.")
    imported.add_argument("dump", type=pathlib.Path, help="LAMMPS text dump (trajectory.dump)")
    imported.add_argument("--scene", type=pathlib.Path, required=True, help="the scene it ran")
    imported.add_argument("--set", dest="overrides", action="append", default=[],
                          metavar="KEY=VALUE", help="the overrides the deck was written with")
    imported.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc")

    fields = sub.add_parser(
        "fields", help="grid a 2D result's velocity and vorticity to NetCDF",
        description="Interpolate the free masses' velocities of RESULT to a regular grid "
        "(Wendland C2 kernel, Shepard-normalised, smoothing length h = 1.3 x the mean particle "
        "spacing unless given, grid spacing h/2) and write u, v and the vorticity as CF "
        "(time, y, x) NetCDF, atomically.")
    fields.add_argument("result", type=pathlib.Path, help="NetCDF file written by mifluid run")
    fields.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc")
    fields.add_argument("--smoothing", type=_quantity("length", positive=True), default=None,
                        help="smoothing length h (default 1.3 x the mean particle spacing)")
    fields.add_argument("--spacing", type=_quantity("length", positive=True), default=None,
                        help="grid spacing (default h/2)")
    fields.add_argument("--colour", metavar="GROUP", default=None,
                        help="also grid the local fraction of GROUP's particles (a shear layer's "
                             "colour, what the Kelvin-Helmholtz criterion reads)")

    analyze = sub.add_parser(
        "analyze", help="judge a result: curls, laminar, shock, dissipation, K-H, Von Karman, drag",
        description="Apply the phenomenon criteria (mifluid.analysis.criteria) to RESULT and write "
        "one row per criterion (phenomenon, passed, value, unit, reason, details) to "
        "PREFIX.csv and PREFIX.json. Always: dissipation; in 2D also curls, laminar and "
        "shock; Kelvin-Helmholtz when --layers are named or the result has exactly two free "
        "groups; Von Karman and the two-way force (drag) with --obstacle. Quantities take units, "
        "e.g. --until '0.5 s'.")
    analyze.add_argument("result", type=pathlib.Path, help="NetCDF file written by mifluid run")
    analyze.add_argument("-o", "--output", type=pathlib.Path, default=None, metavar="PREFIX",
                         help="output prefix (default: RESULT without .nc, plus .criteria)")
    analyze.add_argument("--layers", nargs=2, metavar=("A", "B"),
                         help="the two groups of a shear layer (stacked in y, flowing along x)")
    analyze.add_argument("--obstacle", metavar="GROUP", help="the obstacle's group (Von Karman)")
    analyze.add_argument("--diameter", type=_quantity("length"), default=None,
                         help="obstacle diameter D (default: its extent plus the contact band)")
    analyze.add_argument("--until", type=_quantity("time"), default=None,
                         help="time of the perturbation: laminar means no vortex before it")
    analyze.add_argument("--direction", type=float, nargs=2, default=(1.0, 0.0),
                         metavar=("DX", "DY"), help="direction a shock travels (default 1 0)")

    viscosity = sub.add_parser(
        "viscosity", help="measure the effective viscosity of a scene's fluid",
        description="Fill a periodic box with the fluid of GROUP of SCENE (same mass, density, "
        "placement and interactions), impose vx = A sin(2 pi y / L) and fit its decay "
        "exp(-nu k^2 t), or a damped shear oscillation if the fluid is elastic. Prints nu "
        "beside the estimate z rho pi dv0^4 / (32 m) and writes the verdict as JSON.")
    scene_args(viscosity)
    viscosity.add_argument("--group", required=True, help="the fluid's group")
    viscosity.add_argument("--particles", type=_count(16), default=1500,
                           help="about this many masses in the box (default 1500)")
    viscosity.add_argument("--amplitude", type=_quantity("velocity"), default=0.05,
                           help="wave amplitude A (default 0.05 m/s)")
    viscosity.add_argument("-o", "--output", type=pathlib.Path, default=None, metavar="PREFIX",
                           help="write PREFIX.csv, PREFIX.json and the run as PREFIX.nc")

    characterize = sub.add_parser(
        "characterize", help="measure a scene's flow regime: viscosity, sound speed, Re, Mach",
        description="Measure the fluid of GROUP of SCENE in a periodic box of it (same mass, "
        "placement, velocity noise and interactions): the viscosity nu from a shear wave of "
        "amplitude A = U / (k L) (its largest shear rate is the flow's U / L), the sound speed "
        "c from a longitudinal wave (at most 0.05 m/s); then, for the phenomenon's key length L "
        "(an obstacle's diameter, a layer's vorticity thickness, a jet's width) and speed U: "
        "Re = U L / nu, Ma = U / c, particles across L and the run's length in flow times "
        "(duration U / L). Prints them and writes PREFIX.json.")
    scene_args(characterize)
    characterize.add_argument("--group", required=True, help="the fluid's group")
    characterize.add_argument("--length", type=_quantity("length", positive=True), required=True,
                              help="the key length L, e.g. '0.4 m'")
    characterize.add_argument("--speed", type=_quantity("velocity", positive=True), required=True,
                              help="the key speed U, e.g. '0.2 m/s'")
    characterize.add_argument("--particles", type=_count(16), default=1500,
                              help="about this many masses in the wave boxes (default 1500)")
    characterize.add_argument("--threads", type=_count(1), default=None,
                              help="numba threads (default: all cores)")
    characterize.add_argument("--match", type=pathlib.Path, default=None, metavar="PARENT.json",
                              help="re-choose the z and k of the fluid's interactions (one "
                              "factor each) until nu and c are those of PARENT.json, the "
                              "characterize output of the model this one simplifies (at most "
                              "3 more wave runs); the output then says what was kept and how")
    characterize.add_argument("--match-viscosity-by", choices=["z", "dv0"], default="z",
                              help="with --match, the knob that re-chooses nu: the damping z, "
                              "matching the wave's nu (default), or the viscous range dv0, "
                              "matching nu at U / L within 5 %% (the whole --flow-curve "
                              "each try, its fit read at U / L as Re is: a refined "
                              "thermal fluid's nu follows its range, not z)")
    characterize.add_argument("--cell-particles", type=_count(16), default=None,
                              help="about this many masses in each flow-curve and slip cell "
                              "(default 400; a refined fluid's cells as large as its parent's: "
                              "400 times the refinement squared in 2D)")
    characterize.add_argument("--flow-curve-cell", nargs=2, default=None,
                              metavar=("MASSES", "SECONDS"), action=_FlowCurveCell,
                              help="each flow-curve cell: about MASSES masses forced for "
                              "SECONDS (default: --cell-particles masses, 80 s). The profile "
                              "is read in the second half, which must be steady: a gap g "
                              "settles in g² / (π² ν), 13 s in 400 masses of E3's fluid, 54 s "
                              "in 1600; larger cells resolve slower rates")
    characterize.add_argument("--shear-duration", type=_quantity("time", positive=True),
                              default=None, metavar="SECONDS",
                              help="the shear wave's run (default 60 s: E3's fluid decays by e² "
                              "in about 20 s; shorter for a quick look)")
    characterize.add_argument("--flow-curve", type=_quantity("number", positive=True), nargs="+",
                              default=(), metavar="FACTOR",
                              help="also measure the flow curve: a steady forced shear of the "
                              "fluid (cells of about 400 masses, 80 s each: --flow-curve-cell) "
                              "at each FACTOR x U / L; nu at U / L then gives Re, the wave's stays as a cross-check; four "
                              "factors or more fit sigma = sigma_y + K rate^n, the yield stress "
                              "sigma_y with its error (e.g. 0.25 0.5 1 2 4)")
    characterize.add_argument("--slip", default=None, metavar="GROUP",
                              help="also measure the slip at a wall made like the fixed GROUP "
                              "(its masses' spacing and its interactions with the fluid): a plane "
                              "Couette flow at U / L, 120 s, about 400 masses; the slip length b "
                              "(where the profile's line reaches 0 behind the wall's surface) in "
                              "m and in L, and the share of the driving speed the fluid slides "
                              "at (e.g. obstacle)")
    characterize.add_argument("-o", "--output", type=pathlib.Path, default=None, metavar="PREFIX",
                              help="write the regime to PREFIX.json")

    bench = sub.add_parser("bench", help="measure steps/s against LAMMPS and numpy all-pairs",
                           description="Benchmark 2D periodic systems at the paper's parameters "
                           "(about 30 neighbours within de0) for 1 and 2 threads, beside LAMMPS "
                           "(harmonic/cut + dpd/ext/tstat, 1 and 2 OpenMP threads) and a numpy "
                           "all-pairs version (N <= 5000); then the scenes the workflow spends "
                           "its time on, as its quick profile runs them (street: E3_street "
                           "re95_quick, its temperature, held flow, refreshing band and fixed "
                           "ring; jet: E4_steady_jet held, three held bands), on mifluid and on "
                           "LAMMPS running the same scene (mifluid lammps's deck), each against "
                           "the bench system's particle-steps/s, and where a step of each goes "
                           "(pairs, random force, list rebuilds, held flows, bands, output). "
                           "Names the CPU and its vector instructions; prints a table and "
                           "writes CSV (the step costs beside it, *_costs.csv).")
    bench.add_argument("--sizes", type=_count(16), nargs="+", default=[1000, 5000, 20000, 100000],
                       help="numbers of masses (default: 1000 5000 20000 100000)")
    bench.add_argument("--threads", type=_count(1), nargs="+", default=[1, 2], help="thread counts")
    bench.add_argument("--seconds", type=float, default=2.0,
                       help="approximate measuring time per code and size (default 2)")
    bench.add_argument("--no-lammps", action="store_true", help="skip LAMMPS")
    bench.add_argument("--scenes", nargs="*", choices=["street", "jet"],
                       default=["street", "jet"],
                       help="the workflow's scenes to time (default: street jet; none: "
                            "--scenes with no name); read from config/config.yaml here")
    bench.add_argument("--phyxels", type=int, nargs="*", default=None, metavar="SIDE",
                       help="benchmark the phyxel surface instead: square grids of these sides "
                            "(default 240 500 1000) under 400 particles, numba beside numpy, "
                            "beside the paper's 7.06 s per step")
    bench.add_argument("-o", "--output", type=pathlib.Path, default=BENCH_CSV,
                       help="CSV file (default results/benchmark.csv; with --phyxels "
                            "results/phyxels.csv)")
    play = sub.add_parser(
        "play", help="move an object with the mouse while the scene runs, and record it",
        description="Open a window showing SCENE's masses while it is simulated in real time "
        "(each frame advances 1/FPS s). Hold the left mouse button to drag GROUP (a driven "
        "group: an obstacle, the thurible's pivot): its centre follows the pointer, at most "
        "--max-speed fast. Close the window or press Escape to stop. The motion is written to "
        "the gesture CSV RECORD (t, x, y; straight lines between frames) and a replay scene "
        "(RECORD with .yaml) that `mifluid run` reproduces bit for bit. Without a screen, set "
        "SDL_VIDEODRIVER=dummy.")
    scene_args(play)
    play.add_argument("--group", default=None,
                      help="the driven group the mouse moves (default: the first driven group)")
    play.add_argument("--record", type=pathlib.Path, required=True, metavar="GESTURE.csv",
                      help="gesture file to write (and GESTURE.yaml, the replay scene)")
    play.add_argument("-o", "--output", type=pathlib.Path, default=None, metavar="OUT.nc",
                      help="also write the session's frames as a result file")
    play.add_argument("--duration", type=_quantity("time"), default=None,
                      help="stop after this simulated time (default: when the window closes)")
    play.add_argument("--fps", type=float, default=25.0, help="frames per second (default 25)")
    play.add_argument("--max-speed", type=_quantity("velocity"), default=1.0,
                      help="fastest the object follows the pointer (default 1 m/s)")
    play.add_argument("--size", type=int, default=800, help="window's longest side in pixels")
    play.add_argument("--threads", type=_count(1), default=None, help="numba threads (default: all)")
    refine = sub.add_parser(
        "refine", help="run the phyxel surface under a 2D result's particles (presence field)",
        description="The phyxel refinement (paper section 4): a grid of 1D masses covering the "
        "box, each linked to a rigid substratum and to its four neighbours by linear "
        "visco-elastic links and pressed by every particle within its footprint through a "
        "visco-elastic buffer, stepped at RATE with the particles interpolated between the "
        "result's frames. Writes the deformation (the presence field) as CF (time, y, x) "
        "NetCDF, atomically. Presets: smoke and sand (damped modes), rain and liquid "
        "(oscillating modes).")
    refine.add_argument("result", type=pathlib.Path, help="NetCDF file written by mifluid run")
    refine.add_argument("-o", "--output", type=pathlib.Path, required=True, metavar="OUT.nc")
    refine.add_argument("--preset", default="smoke", help="surface parameters (default smoke)")
    refine.add_argument("--resolution", type=_count(2), default=240,
                        help="phyxels along the box's longer side (default 240)")
    refine.add_argument("--rate", type=_quantity("frequency", positive=True), default=100.0,
                        help="surface steps per second (default 100 Hz)")
    refine.add_argument("--interval", type=_quantity("time", positive=True), default=None,
                        help="time between stored frames (default: the result's)")
    refine.add_argument("--groups", nargs="+", default=None,
                        help="groups that press the surface (default: the free ones)")
    refine.add_argument("--smoke-wire", type=_quantity("length"), nargs=3, default=None,
                        metavar=("X", "Y0", "Y1"),
                        help="render smoke released by a wire across the flow at x = X from "
                        "y = Y0 to Y1: a mass presses the surface from the frame after it crosses "
                        "the wire until it leaves the box along x (wraps), so the smoke is a "
                        "continuous streakline (e.g. '0.4 m' '0.41 m' '1.19 m')")

    render = sub.add_parser(
        "render", help="images of a presence field: PNG of one frame, or a movie (MP4, GIF)",
        description="Light proportional to the deformation (black where there is none), "
        "oversampled by cubic interpolation, scaled so that the 99.5th percentile of the "
        "record is full light. OUT.png: the frame nearest --time (default the last); OUT.mp4 "
        "(H.264, small) or OUT.gif (large): every frame.")
    render.add_argument("presence", type=pathlib.Path, help="NetCDF file written by refine")
    render.add_argument("-o", "--output", type=pathlib.Path, required=True,
                        metavar="OUT.png|OUT.mp4|OUT.gif")
    render.add_argument("--time", type=_quantity("time"), default=None,
                        help="frame time for a PNG (default: the last frame)")
    render.add_argument("--colormap", default="gray", help="matplotlib colormap (default gray)")
    render.add_argument("--oversample", type=_count(1), default=3,
                        help="pixels per phyxel (default 3)")
    return parser


def _refine(args):
    from ..io.atomic import write_netcdf
    from ..refine.phyxels import refine
    started = time.perf_counter()
    presence = refine(_frames_of(args.result), preset=args.preset, resolution=args.resolution,
                      rate=args.rate, output_interval=args.interval, groups=args.groups,
                      progress=sys.stderr.isatty(),
                      wire=None if args.smoke_wire is None else
                      (args.smoke_wire[0], tuple(args.smoke_wire[1:])))
    write_netcdf(presence, args.output, compress=True)
    ny, nx = presence.presence.shape[1:]
    print(f"{args.output}: {ny} x {nx} phyxels, {presence.sizes['time']} frames in "
          f"{time.perf_counter() - started:.2f} s")
    return 0


def _render(args):
    from ..refine.render import record_scale, write_animation, write_image
    field = trajectory.read(args.presence)
    if "presence" not in field:
        raise ResultError(f"{args.presence}: no presence field (write one with mifluid refine)")
    frames = field["presence"].values
    scale = record_scale(frames)
    if args.output.suffix in (".mp4", ".gif"):
        write_animation(frames, args.output, scale, args.oversample, args.colormap)
    elif args.output.suffix == ".png":
        index = -1 if args.time is None else int(np.argmin(np.abs(field.time.values - args.time)))
        write_image(frames[index], args.output, scale, args.oversample, args.colormap)
    else:
        raise UsageError(f"{args.output}: write .png (one frame), .mp4 or .gif (all frames)")
    print(f"written: {args.output}")
    return 0


def _play(args):
    from ..io.atomic import Terminated
    from ..scene import load_scene
    from .play import Player
    player = Player(load_scene(args.scene, args.overrides), group=args.group, fps=args.fps,
                    size=args.size, max_speed=args.max_speed, threads=args.threads)
    stopped = None
    try:
        player.play(duration=args.duration)
    except KeyboardInterrupt as stop:        # Ctrl-C or a signal: a live session cannot be
        stopped = stop                       # played again, so what was played is kept
    finally:
        player.close()
    replay = player.save(args.record, result=args.output)
    print(f"{player.frames} frames, t = {player.sim.time:.3g} s, {player.sim.n} masses; the "
          f"machine managed {player.rate():.1f} frames/s ({player.rate() / args.fps:.2g} x real "
          f"time at {args.fps:g} frames/s)")
    print(f"written: {args.record}, {replay}" + (f", {args.output}" if args.output else ""))
    if stopped is not None:
        terminated = isinstance(stopped, Terminated)
        print(f"{f'terminated ({stopped})' if terminated else 'interrupted'}: the session "
              "until then is kept", file=sys.stderr)
        return 128 + stopped.signum if terminated else 130
    return 0


def _run(args):
    from ..engine.runs import run_to_file
    from ..io.atomic import check_output
    from ..scene import load_scene
    scene = load_scene(args.scene, args.overrides)
    gestures = [group["path"]["file"] for group in scene["groups"].values()
                if group["path"] is not None and group["path"]["type"] == "gesture"]
    check_output(args.output, [args.scene, *gestures])
    outcome = run_to_file(scene, args.output,
                          threads=args.threads, check_stability=not args.force,
                          progress=args.progress, thermo=args.thermo,
                          final_frame=args.final_frame)
    if outcome.error is not None:
        written = (f"\n(frames before the blow-up: {outcome.path})" if outcome.path else
                   f"\n(frames before the blow-up lost: {outcome.lost})" if outcome.lost else "")
        print(f"error: {outcome.error}{written}", file=sys.stderr)
        return 1
    sim, elapsed = outcome.simulation, outcome.seconds
    print(f"{args.output}: {sim.n} masses, {sim.step_index} steps in {elapsed:.2f} s "
          f"({sim.n * sim.step_index / elapsed:.3g} particle-steps/s), {outcome.frames} frames")
    every = f" (every {sim.step_index / sim.rebuilds:.3g} steps)" if sim.rebuilds else ""
    print(f"  {sim.threads.used()}; neighbour lists built {sim.rebuilds} times{every}, skin "
          f"{sim.skin:.3g} m; the time includes the kernels' compilation on a first run")
    return 0


def _check(args):
    from ..engine import Simulation
    from ..engine.timestep import REFERENCE
    from ..scene.format import frame_schedule
    sim = Simulation.from_yaml(args.scene, args.overrides, check_stability=False)
    scene, system = sim.scene, sim.system
    print(f"{args.scene}: scene {scene['name']!r} is valid ({scene['dimension']}D, "
          f"T = {scene['time_step']:.6g} s, {round(scene['duration'] / scene['time_step'])} steps)")
    if sim.step_choice is not None:
        choice = sim.step_choice
        print(f"  time_step: auto chose {choice.time_step:.6g} s: its probe's largest error "
              f"{choice.error:.3g} against the same {choice.probe:.3g} s at T/{REFERENCE}, within "
              f"{choice.budget:.3g} ({', '.join(f'{k} {v:.2g}' for k, v in choice.errors.items())})")
    for g, name in enumerate(system.group_names):
        print(f"  group {name}: {int((system.group == g).sum())} masses, "
              f"{scene['groups'][name]['motion']}")
    for name, interaction in scene["interactions"].items():
        made = (f", {system.links.made[name]} links made at t = 0"
                if name in system.links.made else "")
        heat = (f", temperature kT = {interaction['temperature']:.4g} J (its random force)"
                if interaction.get("temperature") else "")
        print(f"  interaction {name}: {interaction['type']} between "
              f"{', '.join('–'.join(p) for p in interaction['between'])}{made}{heat}")
    print(f"  {len(system.links.i)} linear links")
    every, actual, note = frame_schedule(scene)
    print(f"  frames: {note}" if note else f"  frames every {every} steps ({actual:.6g} s)")
    report = sim.stability()
    print(report.text())
    problems = report.problems()
    for problem in problems:
        print(f"error: {problem}", file=sys.stderr)
    return 2 if problems else 0


def _frames_of(path):
    """The result at ``path`` with its frames (:func:`trajectory.read_result`); a result
    without frames is refused with how its run ended."""
    ds = trajectory.read_result(path)
    if not trajectory.has_frames(ds):
        raise ResultError(f"{path}: no frames to work on ({trajectory.status(ds)})")
    return ds


def _info(args):
    print(trajectory.describe(args.result))
    return 0


def _continue(args):
    from ..engine.simulation import Simulation
    from ..io.atomic import check_output
    check_output(args.output, [args.result])
    sim = Simulation.continued(trajectory.read_result(args.result), threads=args.threads)
    started = time.perf_counter()
    with trajectory.FrameWriter(args.output) as writer:
        sim.run(duration=args.duration, writer=writer, final_frame=args.final_frame)
        writer.finish(sim, "complete", args.output)
    print(f"{args.output}: {sim.n} masses, t = {sim.time:.6g} s, {writer.frames} frames in "
          f"{time.perf_counter() - started:.2f} s")
    return 0


def _join(args):
    from ..io.atomic import check_output
    check_output(args.output, [args.result, args.rest])
    written = trajectory.join(args.result, args.rest, args.output)
    print(f"{written}: {trajectory.describe(written).splitlines()[1].strip()}")
    return 0


def _lammps(args):
    from ..scene import load_scene
    from ..study.lammps_deck import write_deck
    deck = write_deck(load_scene(args.scene, args.overrides), args.output)
    print(f"written: {deck} and {deck.with_name('scene.data')}; run: cd {args.output} && "
          "mpirun -np 2 lmp -in in.mifluid")
    return 0


def _import(args):
    from ..io.atomic import check_output, write_netcdf
    from ..scene import load_scene
    from ..study.lammps_deck import import_dump
    check_output(args.output, [args.dump, args.scene])
    if not args.dump.exists():
        raise FileNotFoundError(f"no such file: {args.dump}")
    written = write_netcdf(import_dump(load_scene(args.scene, args.overrides), args.dump),
                           args.output)
    print(f"written: {written}")
    return 0


def _export_path(args):
    from ..io.export import FORMATS
    return args.output or args.result.with_name(args.result.stem + FORMATS[args.format])


def _analyze_prefix(args):
    """Where ``analyze`` writes its CSV and JSON: ``-o PREFIX``, else RESULT.criteria."""
    return args.output or args.result.with_suffix("").with_name(args.result.stem + ".criteria")


def _prefixed(prefix, suffixes):
    return [] if prefix is None else [prefix.with_name(prefix.name + s) for s in suffixes]


def _output_places(args):
    """What a command will write, as (path, its inputs, whether it is a folder): checked
    before any work (:func:`~mifluid.io.atomic.check_output`)."""
    command = args.command
    if command == "export":
        return [(_export_path(args), [args.result], args.format in ("vtu", "vtk"))]
    if command == "lammps":
        return [(args.output, [args.scene], True)]
    if command in ("fields", "refine"):
        return [(args.output, [args.result], False)]
    if command == "render":
        return [(args.output, [args.presence], False)]
    if command == "analyze":
        return [(p, [args.result], False) for p in _prefixed(_analyze_prefix(args),
                                                              (".csv", ".json"))]
    if command == "viscosity":
        return [(p, [args.scene], False) for p in _prefixed(args.output, (".csv", ".json", ".nc"))]
    if command == "characterize":
        return [(p, [args.scene], False) for p in _prefixed(args.output, (".json",))]
    if command == "bench":
        return [(args.output, [], False)]
    if command == "play":
        from .play import replay_scene_path
        return [(p, [args.scene], False)
                for p in (args.record, replay_scene_path(args.record), args.output) if p]
    return []          # run, continue and import check theirs with their inputs; the rest write nothing


def _export(args):
    from ..io import export
    output = _export_path(args)
    if args.format == "gsd":
        try:
            import gsd  # noqa: F401
        except ImportError:
            raise UsageError("--format gsd needs the gsd package: pip install "
                             "'mifluid[export]'") from None
    written = export.export(_frames_of(args.result), output, args.format)
    print(f"written: {written}")
    return 0


def _quantity(dimension, positive=False):
    """argparse type: a number in SI units or a string with a unit (``positive``: above 0)."""
    from ..scene import UnitError, parse_quantity

    def parse(text):
        try:
            value = parse_quantity(text, dimension)
        except UnitError as error:
            raise argparse.ArgumentTypeError(str(error)) from None
        if positive and not value > 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
        return value
    parse.__name__ = dimension
    return parse


def _count(minimum):
    """argparse type: a whole number of at least ``minimum``."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {value}")
        return value
    parse.__name__ = "count"
    return parse


class _FlowCurveCell(argparse.Action):
    """--flow-curve-cell MASSES SECONDS: (a whole number ≥ 16, a positive time in s)."""

    def __call__(self, parser, namespace, values, option_string=None):
        try:
            cell = (_count(16)(values[0]), _quantity("time", positive=True)(values[1]))
        except argparse.ArgumentTypeError as error:
            parser.error(f"argument {option_string}: {error}")
        setattr(namespace, self.dest, cell)


def _print_verdicts(verdicts):
    for v in verdicts:
        value = "-" if v.value is None or v.value != v.value else f"{v.value:.4g} {v.unit}"
        print(f"  {v.phenomenon:<17} {'PASS' if v.passed else 'fail':<5} {value:<16} {v.reason}")


def _fields(args):
    from ..analysis.fields import fluid_field
    from ..io.atomic import write_netcdf
    field = fluid_field(_frames_of(args.result), spacing=args.spacing,
                        smoothing=args.smoothing, colour=args.colour)
    write_netcdf(field, args.output)
    print(f"{args.output}: {field.sizes['time']} frames of {field.sizes['y']} x "
          f"{field.sizes['x']} nodes, h = {field.attrs['smoothing_length']:.4g} m")
    return 0


def _analyze(args):
    from ..analysis.criteria import analyze, write_verdicts
    from ..analysis.state import result_state
    frames = _frames_of(args.result)
    run_status, count = trajectory.status(frames), frames.sizes["time"]
    if run_status != "complete" or count < 2:
        raise ResultError(f"{args.result}: not judged: the criteria need a complete run of two "
                          f"frames or more; this one is {run_status!r} with {count} frame(s) "
                          "(mifluid info, fields and render still show what it holds)")
    verdicts = analyze(frames, layers=args.layers, obstacle=args.obstacle,
                       until=args.until, direction=args.direction, diameter=args.diameter)
    csv_path, json_path = write_verdicts(verdicts, _analyze_prefix(args))
    print(f"{args.result}:")
    _print_verdicts(verdicts)
    if trajectory.dimension(frames) == 2:
        state = result_state(frames)
        print(f"  medium: {state['state']} from t = {state['start']:.3g} s to {state['end']:.3g} s "
              f"(|psi6| {state['bond_order']:.2f}, {state['crystalline_fraction']:.0%} "
              f"crystalline, non-affine Lindemann {state['lindemann']:.3g}, granular "
              f"temperature {state['granular_temperature']:.3g} m^2/s^2, kinetic/elastic "
              f"{state['kinetic_to_elastic']:.3g})")
    print(f"written: {csv_path}, {json_path}")
    return 0


def _scene_with_group(args):
    """The scene of ``args.scene`` with its ``--set`` overrides, which must have ``args.group``."""
    from ..scene import load_scene
    scene = load_scene(args.scene, args.overrides)
    if args.group not in scene["groups"]:
        raise UsageError(f"{args.scene}: no group {args.group!r}; the scene has "
                         f"{', '.join(scene['groups'])}")
    return scene


def _viscosity(args):
    from ..analysis.criteria import write_verdicts
    from ..io.atomic import write_netcdf
    from ..study.waves import measure_viscosity
    scene = _scene_with_group(args)
    verdict, run = measure_viscosity(scene, args.group, args.particles, args.amplitude,
                                     progress=None)
    _print_verdicts([verdict])
    if args.output is not None:
        write_netcdf(run, f"{args.output}.nc")
        print("written: " + ", ".join(str(p) for p in write_verdicts([verdict], args.output))
              + f", {args.output}.nc")
    return 0


def _characterize(args):
    from ..io.atomic import write_text
    from ..study.regime import KNOBS, RANGE_KNOBS, characterize, match_regime
    scene = _scene_with_group(args)
    options = {"particles": args.particles, "threads": args.threads, "progress": None,
               "flow_curve": args.flow_curve, "slip": args.slip}
    for option in ("shear_duration", "cell_particles"):     # else the study's defaults
        if getattr(args, option) is not None:
            options[option] = getattr(args, option)
    if args.flow_curve_cell is not None:
        options["flow_curve_cell"] = args.flow_curve_cell
    if args.match is None:
        regime = characterize(scene, args.group, args.length, args.speed, **options)
    else:
        regime = match_regime(scene, args.group, args.length, args.speed,
                              _parent_regime(args.match),
                              knobs=RANGE_KNOBS if args.match_viscosity_by == "dv0" else KNOBS,
                              **options)
    print(f"{args.scene}, group {args.group}, L = {args.length:g} m, U = {args.speed:g} m/s:")
    print(f"  viscosity    {regime['nu_m2_s']:.3g} m²/s   {regime['nu_reason']}")
    print(f"  sound speed  {regime['sound_speed_m_s']:.3g} m/s    {regime['sound_reason']}")
    for point in regime.get("flow_curve", []):
        print(f"  flow curve   {point['nominal_rate_1_s']:.3g} 1/s: " + (
            f"failed: {point['failed']}" if "failed" in point else
            f"rate {point['shear_rate_1_s']:.3g} 1/s, stress {point['stress_n_m']:.3g} ± "
            f"{point['stress_stderr_n_m']:.2g} N/m, nu {point['nu_m2_s']:.3g} m²/s, "
            f"profile r² {point['profile_r2']:.3f}"))
    if regime.get("flow_curve"):
        if regime.get("has_yield_stress") is not None:
            print(f"  yield stress {regime['yield_stress_n_m']:.3g} ± "
                  f"{regime['yield_stress_stderr_n_m']:.2g} N/m, flow index n "
                  f"{regime['flow_index']:.3g} ± {regime['flow_index_stderr']:.2g} "
                  f"({'resolved' if regime['has_yield_stress'] else 'none within error'})")
        print(f"  nu at U / L  {regime['nu_flow_m2_s']:.3g} m²/s   {regime['nu_flow_method']} "
              f"(the wave's Re: {regime['reynolds_wave']:.3g})")
    if "slip_failed" in regime:
        print(f"  slip         failed: {regime['slip_failed']}")
    elif args.slip is not None:
        print(f"  slip         at a wall like {args.slip} ({regime['slip_wall_spacing_m']:.3g} m "
              f"apart, surface {regime['slip_contact_m']:.3g} m out), shear "
              f"{regime['wall_shear_rate_1_s']:.3g} 1/s: slip length "
              f"{regime['slip_length_m']:.3g} ± {regime['slip_length_stderr_m']:.2g} m "
              f"({regime['slip_length_l']:.3g} L), sliding at {regime['slip_fraction']:.0%} of "
              f"the wall's relative speed, profile r² {regime['slip_profile_r2']:.3f}")
    error = regime.get("reynolds_stderr", float("nan"))
    shown = f" ± {error:.2g}" if error == error else ""
    print(f"  Re = {regime['reynolds']:.3g}{shown}   Ma = {regime['mach']:.3g}   "
          f"{regime['resolution']:.3g} particles across L   {regime['flow_times']:.3g} flow times")
    if args.match is not None:
        match = regime["match"]
        for status in match["status"].values():
            print(f"  {status}")
        print("  re-chosen: " + (" ".join(match["overrides"]) or "nothing"))
    if args.output is not None:
        path = args.output.with_name(args.output.name + ".json")
        write_text(json.dumps(regime, indent=1, default=float) + "\n", path)
        print(f"written: {path}")
    return 0


def _parent_regime(path):
    """The regime a simplified model must keep: a ``mifluid characterize`` output (JSON)."""
    try:
        regime = json.loads(pathlib.Path(path).read_text())
    except OSError as error:
        raise UsageError(f"--match {path}: cannot read it: {error.strerror}") from None
    except ValueError:
        raise UsageError(f"--match {path}: not JSON (a mifluid characterize output)") from None
    keys = ("nu_m2_s", "sound_speed_m_s")
    if not isinstance(regime, dict) or any(key not in regime for key in keys):
        raise UsageError(f"--match {path}: not a mifluid characterize output (it needs "
                         f"{' and '.join(keys)})")
    return regime


def _bench(args):
    from ..study.bench import run_benchmark, run_phyxel_benchmark
    if args.phyxels is not None:
        output = args.output if args.output != BENCH_CSV else BENCH_CSV.with_name("phyxels.csv")
        run_phyxel_benchmark(args.phyxels or [240, 500, 1000], threads=args.threads,
                             seconds=args.seconds, output=output)
        return 0
    run_benchmark(args.sizes, args.threads, args.seconds, not args.no_lammps, args.output,
                  scenes=args.scenes)
    return 0


def main(argv=None):
    args = _parser().parse_args(argv)
    command = {"run": _run, "check": _check, "info": _info, "export": _export, "lammps": _lammps,
               "continue": _continue, "join": _join,
               "import": _import, "fields": _fields,
               "analyze": _analyze,
               "viscosity": _viscosity, "characterize": _characterize, "bench": _bench, "play": _play, "refine": _refine,
               "render": _render}[args.command]
    from ..io.atomic import Terminated, check_output, drop_stdout, terminate_like_ctrl_c
    try:
        with terminate_like_ctrl_c():
            for path, inputs, folder in _output_places(args):
                check_output(path, inputs, folder=folder)
            code = command(args)
            sys.stdout.flush()          # a closed pipe shows here, not at the exit
            return code
    except BrokenPipeError:             # `mifluid info RESULT | head`: the reader has gone
        drop_stdout()
        return 141                      # as a program ended by SIGPIPE
    except SceneError as error:
        print(f"error: the scene has {len(error.problems)} problem(s):\n{error}", file=sys.stderr)
    except (MifluidError, FileNotFoundError) as error:
        print(f"error: {error}", file=sys.stderr)
    except KeyboardInterrupt as stop:
        terminated = isinstance(stop, Terminated)
        print(f"{f'terminated ({stop})' if terminated else 'interrupted'}: nothing was written",
              file=sys.stderr)
        return 128 + stop.signum if terminated else 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
