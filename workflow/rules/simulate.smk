# One simulation per (experiment, case, seed), then its criteria.
import json
import shlex


rule simulate:
    output:
        "results/runs/{experiment}/{case}/seed{seed}.nc",
    log:
        "results/logs/simulate/{experiment}/{case}/seed{seed}.log",
    benchmark:
        "results/benchmarks/{experiment}/{case}/seed{seed}.tsv"
    params:
        scene=lambda w: RUNS[w.experiment, w.case]["scene"],
        overrides=lambda w: " ".join(f"--set {shlex.quote(o)}"
                                     for o in RUNS[w.experiment, w.case]["overrides"]),
        code=ENGINE_CODE,
    threads: PROFILE["threads"]
    shell:
        "{PY} analysis/simulate.py {params.scene} {output} --seed {wildcards.seed} "
        "--threads {threads} {params.overrides} > {log} 2>&1"


rule judge:
    input:
        "results/runs/{experiment}/{case}/seed{seed}.nc",
    output:
        "results/criteria/{experiment}/{case}/seed{seed}.json",
    log:
        "results/logs/judge/{experiment}/{case}/seed{seed}.log",
    params:
        analysis=lambda w: shlex.quote(json.dumps(
            config["experiments"][w.experiment].get("analysis", {}))),
        code=ANALYSIS_CODE,
    shell:
        "{PY} analysis/judge.py {input} {output} --analysis {params.analysis} > {log} 2>&1"


rule fields:
    input:
        "results/runs/{experiment}/{case}/seed{seed}.nc",
    output:
        "results/fields/{experiment}/{case}/seed{seed}.nc",
    log:
        "results/logs/fields/{experiment}/{case}/seed{seed}.log",
    shell:
        "{PY} analysis/fields.py {input} {output} > {log} 2>&1"
