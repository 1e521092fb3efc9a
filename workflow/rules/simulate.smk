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


def feedback_spec(w):
    """The case's feedback entry (object, reference variant), or {}."""
    variant = RUNS[w.experiment, w.case]["variant"]
    return config["experiments"][w.experiment]["variants"][variant].get("feedback", {})


def judge_inputs(w):
    inputs = {"result": f"results/runs/{w.experiment}/{w.case}/seed{w.seed}.nc"}
    if feedback_spec(w):
        inputs["reference"] = (f"results/runs/{w.experiment}/{feedback_spec(w)['reference']}/"
                               f"seed{w.seed}.nc")
    return inputs


rule judge:
    input:
        unpack(judge_inputs),
    output:
        "results/criteria/{experiment}/{case}/seed{seed}.json",
    log:
        "results/logs/judge/{experiment}/{case}/seed{seed}.log",
    params:
        analysis=lambda w: shlex.quote(json.dumps(
            config["experiments"][w.experiment].get("analysis", {}))),
        feedback=lambda w, input: (f"--reference {input.reference} --object "
                                   f"{shlex.quote(feedback_spec(w)['object'])}"
                                   if feedback_spec(w) else ""),
        code=ANALYSIS_CODE,
    shell:
        "{PY} analysis/judge.py {input.result} {output} --analysis {params.analysis} "
        "{params.feedback} > {log} 2>&1"


rule fields:
    input:
        "results/runs/{experiment}/{case}/seed{seed}.nc",
    output:
        "results/fields/{experiment}/{case}/seed{seed}.nc",
    log:
        "results/logs/fields/{experiment}/{case}/seed{seed}.log",
    shell:
        "{PY} analysis/fields.py {input} {output} > {log} 2>&1"
