"""Simulate one case of the workflow to NetCDF.

A physics failure does not stop the workflow: a scene whose time step the
stability analysis refuses, or a run that blows up, still gives OUT, with
``run_status`` saying REFUSED or FAILED (and, for a blow-up, the frames before
it), so that the tables record a failed row. A mistake in the scene or the
configuration stops with exit status 2. With ``--engine lammps`` the scene runs in
LAMMPS on ``--threads`` MPI ranks (mifluid lammps, then mifluid import). With ``--matched``
and ``--skip-outside TARGET`` (a simplification of the search and its variant's target regime),
a model whose measured regime, before it runs (at the target's speed and length), is outside
the bounds of every phenomenon the target bounds (mifluid.study.regime.outside_each) is not
simulated: OUT then has no frames and says why (``NOT RUN: outside its regime: …``), and
the judge records it outside its regime; nor is one whose linearised interaction makes no
link at t = 0 (the model without that interaction, which the search runs as no_NAME: ``NOT
RUN: a linearised interaction made no link: …``, judged "not run").
"""

import argparse
import json
import pathlib
import sys

from mifluid.apps import workflow
from mifluid.engine.model import build_system
from mifluid.engine.runs import run_to_file
from mifluid.errors import UsageError
from mifluid.io import trajectory
from mifluid.io.atomic import write_netcdf
from mifluid.scene import SceneError, load_scene
from mifluid.study.phenomena import NOT_LINKED, NOT_RUN
from mifluid.study.regime import outside_each


THERMO_STEPS = 5000      # a line every 5 to 10 s of the paper's flows: tens of lines a log


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", help="base scene (YAML)")
    parser.add_argument("output", help="result file (NetCDF)")
    parser.add_argument("--seed", type=int, required=True, help="scene seed")
    parser.add_argument("--threads", type=int, default=1,
                        help="numba threads (LAMMPS: MPI ranks)")
    parser.add_argument("--engine", choices=["mifluid", "lammps"], default="mifluid",
                        help="what runs the scene (default mifluid)")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE", help="scene override (repeatable)")
    parser.add_argument("--thermo", type=int, default=THERMO_STEPS, metavar="STEPS",
                        help=f"a thermo line in the log every STEPS steps (default {THERMO_STEPS})")
    parser.add_argument("--matched", type=pathlib.Path, default=None, metavar="REGIME.json",
                        help="a mifluid characterize --match output: its re-chosen z and k "
                        "are applied after the overrides")
    parser.add_argument("--skip-outside", default=None, metavar="TARGET",
                        help="JSON of the target regime: with --matched, a model whose matched "
                        "regime is outside it is not run (its result says why)")
    args = parser.parse_args(argv)
    if args.skip_outside is not None and args.matched is None:
        parser.error("--skip-outside needs --matched (the regime it is checked on)")
    regime = None if args.matched is None else json.loads(args.matched.read_text())
    matched = [] if regime is None else regime["match"]["overrides"]
    try:
        scene = load_scene(args.scene, args.overrides + matched + [f"seed={args.seed}"])
    except SceneError as error:
        print(f"error: the scene has {len(error.problems)} problem(s):\n{error}", file=sys.stderr)
        return 2
    target = {} if args.skip_outside is None else json.loads(args.skip_outside)
    judged = outside_each(regime, target.get("phenomena", [])) if target else {}
    reasons = list(dict.fromkeys(r for numbers in judged.values() for r in numbers["outside"]))
    if judged and all(numbers["outside"] for numbers in judged.values()):
        return not_run(scene, f"{NOT_RUN}: " + "; ".join(reasons), args.output)
    linear = any(entry["type"] == "linear" for entry in scene["interactions"].values())
    made = build_system(scene).links.made if target and linear else {}   # (placed twice then)
    unlinked = [name for name, count in made.items() if count == 0]
    if unlinked:           # the search's model without that interaction, run as no_NAME
        return not_run(scene, f"{NOT_LINKED}: {', '.join(unlinked)} made no link at t = 0 (no "
                       f"pair closer than its threshold): the model without "
                       f"{', '.join(unlinked)}", args.output, made)
    if args.engine == "lammps":
        from mifluid.study.lammps_deck import run_in_lammps
        try:
            print(f"{run_in_lammps(scene, args.output, ranks=args.threads)}: complete in "
                  f"LAMMPS on {args.threads} MPI rank(s)")
        except UsageError as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        return 0
    outcome = run_to_file(scene, args.output, threads=args.threads, progress=False,
                          keep_failures=True, thermo=args.thermo)
    sim = outcome.simulation
    done = f"; {sim.n} masses, {sim.step_index} steps" if sim is not None else ""
    print(f"{args.output}: {outcome.status}{done}")
    return 0


def not_run(scene, status, output, links_made=None):
    """Write the frameless result of a simplification not run, saying why (``status``);
    returns the exit status 0."""
    write_netcdf(trajectory.without_frames(scene, status, links_made), output)
    print(f"{output}: {status}")
    return 0


def rule_arguments(snakemake):
    """The command line of a ``simulate`` job."""
    matched = ["--matched", snakemake.input.regime] if "regime" in snakemake.input.keys() else []
    if matched and snakemake.params.skip_outside:
        matched += ["--skip-outside", json.dumps(snakemake.params.skip_outside)]
    return ([snakemake.input.scene, snakemake.output[0], "--seed", snakemake.wildcards.seed,
             "--threads", snakemake.threads, "--engine", snakemake.params.engine] + matched
            + [word for override in snakemake.params.overrides for word in ("--set", override)])


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))
