"""The bridge between Snakemake's ``script:`` directive and the workflow scripts (``analysis/``).

Every script has its own command line, ``main(argv)``, so it can be run and tested by hand.
Run by Snakemake (which defines the ``snakemake`` object in the script), :func:`run` builds that
command line from the rule (inputs, outputs, params, wildcards, threads), runs numba on the
job's threads, sends the script's output to the rule's log and returns its exit status.
Snakemake runs ``script:`` with its own interpreter, so the rules need no path to Python.
"""

import argparse
import contextlib
import os
import pathlib
import re
import shlex
import sys
import traceback

from ..io.atomic import terminate_like_ctrl_c


def wake_table_parser(description):
    """The command line the wake tables share (analysis/convergence.py, one_flow_curve.py,
    reynolds_curve.py, st_split.py): the output prefix OUT (the script's docstring names its
    files), ``--results``, ``--experiment`` and ``--seeds``; each script adds its cases."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path,
                        help="output prefix (OUT.csv, .md, .png; OUT.json of the one flow curve)")
    parser.add_argument("--results", type=pathlib.Path, default=pathlib.Path("results"),
                        help="the workflow's results folder (criteria/, navier_stokes/)")
    parser.add_argument("--experiment", required=True)
    parser.add_argument("--seeds", nargs="+", type=int, required=True)
    return parser


def wake_table_arguments(snakemake, *words):
    """The command line of a wake table's job (:func:`wake_table_parser`): the output without
    its suffix, the rule's ``results``, ``experiment`` and ``seeds`` params, then ``words``."""
    return [str(pathlib.Path(snakemake.output[0]).with_suffix("")), "--results",
            str(snakemake.params.results), "--experiment", snakemake.params.experiment,
            "--seeds", *map(str, snakemake.params.seeds), *words]


def run(main, arguments):
    """Exit status of ``main(arguments(snakemake))`` with output in the rule's log, or of
    ``main()`` (the script's command line) when the script was not started by Snakemake."""
    snakemake = sys.modules["__main__"].__dict__.get("snakemake")
    if snakemake is None:
        return main()
    argv = [str(a) for a in arguments(snakemake)]
    _use_the_jobs_threads(snakemake.threads)
    with open(snakemake.log[0], "w", encoding="utf-8") as log, \
            contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        print("command:", _command(argv), flush=True)
        try:
            with terminate_like_ctrl_c():      # Snakemake stops a job with SIGTERM
                return main(argv)
        except SystemExit as stop:
            return stop.code
        except BaseException:
            traceback.print_exc()
            return 1


def _command(argv):
    """The job's command line as one pastes it into a shell in the project's folder: this
    Python, the script (Snakemake runs a copy of it, ``tmpXXXX.NAME.py``) and its arguments,
    quoted."""
    started = getattr(sys.modules["__main__"], "__file__", None) or "SCRIPT.py"
    script = re.sub(r"^tmp[^.]*\.", "", pathlib.Path(started).name)
    return shlex.join([sys.executable, f"analysis/{script}", *argv])


def _use_the_jobs_threads(threads):
    """numba's parallel kernels on the threads Snakemake gave the job, not on every core: two
    jobs of two threads on two cores lose a time slice at each barrier (tests/conftest.py).
    A script that has not loaded numba gets it through the environment (no import for the
    jobs that never compile)."""
    if "numba" not in sys.modules:
        os.environ["NUMBA_NUM_THREADS"] = str(max(1, int(threads)))
        return
    from ..jit import numba
    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
