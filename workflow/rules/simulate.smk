# One simulation per (experiment, case, seed), the regime of its fluid, then its criteria and
# the field they judged. A simplification of a variant with a target regime first re-chooses
# its z and k to keep the variant's viscosity and sound speed (characterize --match), then
# runs with them.


rule simulate:
    input:
        unpack(simulate_inputs),
    output:
        "results/runs/{experiment}/{case}/seed{seed}.nc",
    log:
        "results/logs/simulate/{experiment}/{case}/seed{seed}.log",
    benchmark:
        "results/benchmarks/{experiment}/{case}/seed{seed}.tsv"
    params:
        overrides=lambda w: RUNS[w.experiment, w.case]["overrides"],
        engine=lambda w: RUNS[w.experiment, w.case]["engine"],
        skip_outside=skipped_outside_regime,
        code=ENGINE_CODE,
    threads: PROFILE["threads"]
    conda:
        ENV
    script:
        "../../analysis/simulate.py"


rule characterize:
    input:
        unpack(characterize_inputs),
    output:
        "results/regime/{experiment}/{case}.json",
    log:
        "results/logs/characterize/{experiment}/{case}.log",
    benchmark:
        "results/benchmarks/characterize/{experiment}/{case}.tsv"
    params:
        command=lambda w, input, output, threads: characterize_command(w, input, output, threads),
        code=STUDY_CODE,
    threads: PROFILE["threads"]
    conda:
        ENV
    script:
        "../../analysis/command.py"


rule judge:
    input:
        unpack(judge_inputs),
    output:
        criteria="results/criteria/{experiment}/{case}/seed{seed}.json",
        fields="results/fields/{experiment}/{case}/seed{seed}.nc",
    log:
        "results/logs/judge/{experiment}/{case}/seed{seed}.log",
    benchmark:
        "results/benchmarks/judge/{experiment}/{case}/seed{seed}.tsv"
    params:
        analysis=analysis_options,
        feedback=feedback_spec,
        regime=target_regime,
        code=STUDY_CODE,     # the criteria and mifluid.study's verdicts (an engine change reruns
                             # the simulation, hence the judge, anyway)
    group:
        "analysis"
    conda:
        ENV
    script:
        "../../analysis/judge.py"
