"""The Navier-Stokes answer of a particle wake's own box (DESIGN §8): the scene's box, body,
held bulk velocity and refreshing bands by lattice Boltzmann
(mifluid.study.lattice_boltzmann.periodic_wake), at the particle runs' measured Re (the mean
over their seeds, or with ``--reynolds-from`` the one flow curve's Re of the case, from
analysis/one_flow_curve.py) and the body's diameter as the fluid sees it (the judge's D).

Writes OUT.json: ``status`` ("complete", or "none" with the ``reason`` a scene has no same-box
counterpart), the ``box``, ``reynolds`` (with each seed's own and the ``reynolds_source``), one
entry of ``runs`` per resolution (St of the probe and of the lift, C_d, C_l amplitude, L_r / D,
cells, steps, seconds) and the finest as ``answer``; with ``--onset LOW HIGH``, ``onset``: the
Re where the box starts to shed, bracketed to 2 % (``bracket``: the largest steady and the
smallest shedding Re tried, the ``runs`` of the bisection) or the ``reason`` it could not be.
Each run is cached under CACHE by its box, Re, resolution, lattice speed, length and the
solver's code, so a rerun of the tables or another case with the same geometry and Re costs
nothing.

    python analysis/same_box.py results/navier_stokes/E3_street/re95_quick.json \\
        --scene config/scenes/e3_street.yaml --set "forcing.flow.velocity=0.09" \\
        --criteria results/criteria/E3_street/re95_quick/seed1.json --resolutions 20 40
"""

import argparse
import dataclasses
import hashlib
import json
import math
import pathlib
import sys

from mifluid.apps import workflow
from mifluid.io.atomic import write_text
from mifluid.scene import load_scene

# cells across D and the lattice speed of U there (Ma_lattice = √3 × it): diffusive scaling
# above 20, the compressibility error falling with the resolution's
LATTICE_SPEEDS = {20: 0.05, 30: 0.0333, 40: 0.025, 60: 0.0167, 80: 0.0125}


def measured(records):
    """(Re of each complete seed, the mean of the finite ones, the judge's D in m) or a reason."""
    complete = [r for r in records if r["status"] == "complete"]
    street = [next((v for v in r["verdicts"] if v["phenomenon"] == "von_karman"), None)
              for r in complete]
    if not complete or street[0] is None:
        return None, "no complete particle run with a wake verdict"
    seeds = [((r.get("regime") or {}).get("by_phenomenon", {}).get("von_karman") or {}).get(
        "reynolds") for r in complete]            # the wake's own Re (its measured U and D)
    finite = [re for re in seeds if isinstance(re, (int, float)) and math.isfinite(re)]
    if not finite:
        return None, "the particle runs measured no Re (the shear wave did not decay)"
    return (seeds, sum(finite) / len(finite), street[0]["details"]["diameter_m"]), ""


def cached_wake(box, reynolds, cells, flow_times, cache):
    """periodic_wake(box, Re, cells, ...) from CACHE, or run and stored there."""
    from mifluid.study import lattice_boltzmann
    code = hashlib.sha256(pathlib.Path(lattice_boltzmann.__file__).read_bytes()).hexdigest()
    key = json.dumps([dataclasses.asdict(box), round(reynolds, 2), cells,
                      LATTICE_SPEEDS[cells], flow_times, code[:16]], sort_keys=True)
    path = cache / (hashlib.sha256(key.encode()).hexdigest()[:20] + ".json")
    if path.exists():
        return json.loads(path.read_text())
    result = lattice_boltzmann.periodic_wake(box, reynolds, cells, LATTICE_SPEEDS[cells],
                                             flow_times)
    write_text(json.dumps(result, indent=1), path)
    return result


def onset(box, bracket, cells, flow_times, cache):
    """The same box's onset of shedding bracketed by bisection
    (:func:`mifluid.study.lattice_boltzmann.onset_reynolds`) between the ``bracket`` (low,
    high), each run cached: ``bracket`` [steady, shedding] Re and the ``runs``; or a
    ``reason`` the bracket does not hold."""
    from mifluid.study.lattice_boltzmann import onset_reynolds
    runs = []

    def sheds(reynolds):
        found = cached_wake(box, reynolds, cells, flow_times, cache)
        runs.append({"reynolds": reynolds, "strouhal": found["strouhal"],
                     "lift_amplitude": found["lift_amplitude"],
                     "wake_length_d": found["wake_length_d"]})
        return math.isfinite(found["strouhal"])
    try:
        steady, shedding = onset_reynolds(sheds, *bracket)
    except ValueError as error:
        return {"bracket": None, "reason": str(error), "cells_per_diameter": cells, "runs": runs}
    return {"bracket": [steady, shedding], "reason": "", "cells_per_diameter": cells,
            "runs": runs}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path, help="the answer (JSON)")
    parser.add_argument("--scene", type=pathlib.Path, required=True, help="the particle scene")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE", help="the case's overrides, as for mifluid run")
    parser.add_argument("--criteria", type=pathlib.Path, nargs="+", required=True,
                        help="the judge's records of the case, one per seed")
    parser.add_argument("--obstacle", default="obstacle", help="the body's group")
    parser.add_argument("--resolutions", type=int, nargs="+", default=[20],
                        choices=sorted(LATTICE_SPEEDS), help="cells across D (default 20)")
    parser.add_argument("--flow-times", type=float, default=150.0,
                        help="length of each run in D / U (the second half sampled)")
    parser.add_argument("--reynolds-from", nargs=2, metavar=("ONE_CURVE", "CASE"),
                        help="run at CASE's Re from the one flow curve of its fluid "
                             "(analysis/one_flow_curve.py's JSON), not its own seeds' mean")
    parser.add_argument("--onset", type=float, nargs=2, metavar=("LOW", "HIGH"),
                        help="also bracket the Re where the same box starts to shed, by "
                             "bisection to 2 %% between LOW (steady) and HIGH (the particle "
                             "runs' Re where the box sheds there), at the coarsest resolution")
    parser.add_argument("--cache", type=pathlib.Path, default=pathlib.Path(
        "results/navier_stokes/cache"), help="where runs are kept by geometry and Re")
    args = parser.parse_args(argv)
    from mifluid.study.lattice_boltzmann import wake_box
    scene = load_scene(args.scene, args.overrides)
    found, reason = measured([json.loads(p.read_text()) for p in args.criteria])
    source = "the particle runs' own, the mean over their seeds"
    if found and args.reynolds_from:
        one_curve = json.loads(pathlib.Path(args.reynolds_from[0]).read_text())
        numbers = one_curve["cases"].get(args.reynolds_from[1])
        if numbers is None:
            parser.error(f"--reynolds-from: no case {args.reynolds_from[1]!r} in "
                         f"{args.reynolds_from[0]}")
        source = f"the one flow curve of {', '.join(one_curve['cases'])}"
        if math.isfinite(numbers["reynolds"]):
            found = (found[0], numbers["reynolds"], found[2])
        else:
            found, reason = None, f"no Re from the one flow curve: {one_curve['reason']}"
    answer = {"status": "none", "reason": reason}
    if found:
        seeds, reynolds, diameter = found
        try:
            box = wake_box(scene, args.obstacle, diameter)
        except ValueError as error:
            answer["reason"] = str(error)
        else:
            runs = []
            for cells in sorted(args.resolutions):
                runs.append(cached_wake(box, reynolds, cells, args.flow_times, args.cache))
                print(f"Re {reynolds:.1f}, {cells} cells across D: St "
                      f"{runs[-1]['probe_strouhal']:.4f} (lift {runs[-1]['strouhal']:.4f}),"
                      f" C_d {runs[-1]['drag_coefficient']:.3f}, C_l "
                      f"{runs[-1]['lift_amplitude']:.3f}, L_r {runs[-1]['wake_length_d']:.2f} D",
                      flush=True)
            answer = {"status": "complete", "reason": "", "box": dataclasses.asdict(box),
                      "reynolds": reynolds, "reynolds_seeds": seeds,
                      "reynolds_source": source, "flow_times": args.flow_times,
                      "runs": runs, "answer": runs[-1]}
            if args.onset:     # the particle runs' Re is the upper end where it sheds
                low, high = args.onset
                high = reynolds if math.isfinite(runs[0]["strouhal"]) else high
                answer["onset"] = onset(box, (low, high), min(args.resolutions),
                                        args.flow_times, args.cache)
                print(f"onset: {answer['onset']['reason'] or answer['onset']['bracket']}")
    if answer["status"] != "complete":
        print(f"no same-box answer: {answer['reason']}")
    write_text(json.dumps(answer, indent=1), args.output)
    return 0


def rule_arguments(snakemake):
    """The command line of the ``same_box_wake`` job."""
    words = [snakemake.output[0], "--scene", snakemake.input.scene, "--criteria",
             *snakemake.input.criteria, "--obstacle", snakemake.params.obstacle,
             "--resolutions", *map(str, snakemake.params.resolutions),
             "--flow-times", str(snakemake.params.flow_times),
             *(["--onset", *map(str, snakemake.params.onset)] if snakemake.params.onset else []),
             *(["--reynolds-from", snakemake.input.one_curve, snakemake.wildcards.case]
               if "one_curve" in snakemake.input.keys() else []),
             "--cache", snakemake.params.cache]
    for override in snakemake.params.overrides:
        words += ["--set", override]
    return words


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))
