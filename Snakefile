# The minimal-model search of Habibi, Luciani & Vapillon (1996) as a workflow:
# simulate every experiment x variant x seed (and every simplification of the
# variants marked `search`), judge each run with the phenomenon criteria, and
# gather the pass/fail tables and the figures.
#
#   snakemake --cores 2                          # quick profile (config/config.yaml)
#   snakemake --cores 2 --config profile=full    # paper-scale
#   snakemake --report results/report.html       # tables and figures in one page
#   snakemake --workflow-profile workflow/profiles/slurm --config profile=full   # a cluster
import pathlib
import sys

from snakemake.utils import validate

from mifluid.search import plan

configfile: "config/config.yaml"
validate(config, "config/config.schema.yaml")
if config["profile"] not in config["profiles"]:
    raise ValueError(f"config: profile {config['profile']!r} is not one of "
                     f"{', '.join(config['profiles'])}")

PY = sys.executable          # the environment snakemake runs in (the project's .venv)


def source_hash(*names):
    """Hash of mifluid modules: a rule with it in its params reruns when that code changes."""
    import hashlib
    import mifluid
    package = pathlib.Path(mifluid.__file__).parent
    digest = hashlib.sha256()
    for name in names:
        digest.update((package / f"{name}.py").read_bytes())
    return digest.hexdigest()[:16]


ENGINE_CODE = source_hash("kernels", "model", "paths", "scene", "schema", "simulation", "sources",
                          "output", "units")
ANALYSIS_CODE = source_hash("fields", "vortices", "phenomena", "phyxels", "render")
PROFILE = config["profiles"][config["profile"]]
RUNS = plan(config)
EXPERIMENTS = list(config["experiments"])

report: "workflow/report/workflow.rst"

wildcard_constraints:
    experiment="[A-Za-z0-9_]+",
    case="[A-Za-z0-9_~]+",
    seed=r"\d+",


def run_files(pattern, search=None):
    """Every (experiment, case, seed) of the plan in ``pattern``; search: only variants (False)
    or only simplifications (True)."""
    return [pattern.format(experiment=e, case=c, seed=s)
            for (e, c), run in RUNS.items() for s in run["seeds"]
            if search is None or (run["simplification"] is not None) == search]


include: "workflow/rules/simulate.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"


rule all:
    input:
        "results/minimal_models.csv",
        "results/minimal_search.csv",
        "results/phyxels/zone.png",
        "results/speed_error/summary.md",
        run_files("results/fields/{experiment}/{case}/seed{seed}.nc", search=False),
        expand("results/figures/{experiment}/chronogram.png", experiment=EXPERIMENTS),
        expand("results/figures/{experiment}/vorticity.png", experiment=EXPERIMENTS),
        expand("results/figures/{experiment}/spectra.png",
               experiment=[e for e, spec in config["experiments"].items()
                           if "obstacle" in spec.get("analysis", {})]),
        expand("results/figures/{experiment}/animation.gif",
               experiment=[e for e, spec in config["experiments"].items() if spec.get("animation")]),
        expand("results/figures/{experiment}/objects.png",
               experiment=[e for e, spec in config["experiments"].items() if "object" in spec]),
        [f"results/figures/{e}/refined_{preset}.{suffix}"
         for e, spec in config["experiments"].items() if "refine" in spec
         for preset in spec["refine"]["presets"] for suffix in ("png", "gif")],
        expand("results/figures/{experiment}/drag.png",
               experiment=[e for e, spec in config["experiments"].items()
                           if "object" in spec and "obstacle" in spec.get("analysis", {})]),
