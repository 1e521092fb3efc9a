# The minimal-model search of Habibi, Luciani & Vapillon (1996) as a workflow:
# simulate every experiment x variant x seed (and every simplification of the
# variants marked `search`), judge each run with the phenomenon criteria, and
# gather the pass/fail tables and the figures.
#
#   snakemake --cores 2                          # quick profile (config/config.yaml)
#   snakemake --cores 2 --config profile=full    # paper-scale
#   snakemake --report results/report.html       # tables and figures in one page
#   snakemake --workflow-profile workflow/profiles/slurm --config profile=full   # a cluster
#
# Layout (the Snakemake workflow catalog's): helpers in workflow/rules/common.smk, rules in
# workflow/rules/*.smk, each calling a script of analysis/ through `script:` (Snakemake's own
# Python runs it), one environment for every rule (workflow/envs/mifluid.yaml).
import os

from snakemake.utils import min_version, validate

# One BLAS thread per job (a job's numba threads are its `threads`, set by
# mifluid.apps.workflow): jobs side by side would otherwise each take every core.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

min_version("9.0")

configfile: "config/config.yaml"


validate(config, "config/config.schema.yaml")
if config["profile"] not in config["profiles"]:
    raise ValueError(f"config: profile {config['profile']!r} is not one of "
                     f"{', '.join(config['profiles'])}")

report: "workflow/report/workflow.rst"

wildcard_constraints:
    experiment="[A-Za-z0-9_]+",
    case="[A-Za-z0-9_~]+",
    seed=r"\d+",


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"


rule all:
    input:
        "results/minimal_models.csv",
        "results/minimal_search.csv",
        "results/fidelity.csv",
        "results/readme_numbers.md",
        "results/figures/strouhal.png",
        "results/figures/regime_map.png",
        "results/phyxels/zone.png",
        "results/speed_error/summary.md",
        expand("results/figures/{experiment}/chronogram.png", experiment=EXPERIMENTS),
        expand("results/figures/{experiment}/vorticity.png", experiment=EXPERIMENTS),
        expand("results/figures/{experiment}/spectra.png",
               experiment=experiments_with(lambda spec: "obstacle" in spec.get("analysis", {}))),
        expand("results/figures/{experiment}/animation.mp4",
               experiment=experiments_with(lambda spec: spec.get("animation"))),
        expand("results/figures/{experiment}/objects.png",
               experiment=experiments_with(lambda spec: "object" in spec)),
        [f"results/figures/{e}/refined_{preset}.{suffix}"
         for e in experiments_with(lambda spec: "refine" in spec)
         for preset in config["experiments"][e]["refine"]["presets"] for suffix in ("png", "mp4")],
        ["results/fidelity/convergence.md"] if CONVERGENCE else [],
        ["results/fidelity/st_split.md"] if ST_SPLIT else [],
        ["results/fidelity/reynolds_curve.md"] if REYNOLDS_CURVE else [],
        expand("results/figures/{experiment}/drag.png",
               experiment=experiments_with(lambda spec: "object" in spec
                                           and "obstacle" in spec.get("analysis", {}))),
