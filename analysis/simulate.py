"""Simulate one case of the workflow to NetCDF.

A physics failure does not stop the workflow: a scene whose time step the
stability analysis refuses, or a run that blows up, still gives OUT, with
``run_status`` saying REFUSED or FAILED (and, for a blow-up, the frames before
it), so that the tables record a failed row. A mistake in the scene or the
configuration stops with exit status 2.
"""

import argparse
import sys

import xarray as xr
import yaml

from mifluid import BlowUp, SceneError, Simulation, UnstableScene, load_scene, write_netcdf
from mifluid.output import code_version


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scene", help="base scene (YAML)")
    parser.add_argument("output", help="result file (NetCDF)")
    parser.add_argument("--seed", type=int, required=True, help="scene seed")
    parser.add_argument("--threads", type=int, default=1, help="numba threads")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE", help="scene override (repeatable)")
    args = parser.parse_args(argv)
    overrides = args.overrides + [f"seed={args.seed}"]
    try:
        scene = load_scene(args.scene, overrides)
        sim = Simulation(scene, threads=args.threads)
    except SceneError as error:
        print(f"error: the scene has {len(error.problems)} problem(s):\n{error}", file=sys.stderr)
        return 2
    except UnstableScene as error:
        refused = xr.Dataset(attrs={
            "Conventions": "CF-1.11", "title": f"mifluid run of scene {scene['name']} (refused)",
            "run_status": f"REFUSED: {error}", "scene": yaml.safe_dump(dict(scene), sort_keys=False),
            "scene_name": scene["name"], "mifluid_version": code_version()})
        write_netcdf(refused, args.output)
        print(f"refused: {error}")
        return 0
    try:
        dataset = sim.run(progress=False)
        dataset.attrs["run_status"] = "complete"
    except BlowUp as error:
        dataset = sim.to_dataset()
        dataset.attrs["run_status"] = f"FAILED: {error}"
    write_netcdf(dataset, args.output)
    print(f"{args.output}: {dataset.attrs['run_status']}; {sim.n} masses, {sim.step_index} steps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
