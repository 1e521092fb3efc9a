# Figures per experiment: chronograms, vorticity with the detected cores, Strouhal spectra;
# for the reactive scenes (E5) animations, the object's path and load, drag against speed; the
# phyxel refinement and its study; the speed-against-error study. A figure's kind is its rule's
# name (analysis/figures.py). Figures are quick: local jobs on a cluster.

localrules: chronogram, vorticity, spectra, objects, drag, refined_figure, strouhal, regime_map, speed_error


rule chronogram:
    input:
        runs=experiment_runs,

    output:
        report("results/figures/{experiment}/chronogram.png", caption="../report/chronogram.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_chronogram.log",
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule vorticity:
    input:
        runs=experiment_runs,
        fields=experiment_fields,

    output:
        report("results/figures/{experiment}/vorticity.png", caption="../report/vorticity.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_vorticity.log",
    params:
        code=ANALYSIS_CODE,
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule spectra:
    input:
        runs=experiment_runs,
        fields=experiment_fields,
        criteria=experiment_criteria,

    output:
        report("results/figures/{experiment}/spectra.png", caption="../report/spectra.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_spectra.log",
    params:
        obstacle=lambda w: config["experiments"][w.experiment]["analysis"]["obstacle"],
        code=ANALYSIS_CODE,
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule animation:
    input:
        runs=experiment_runs,

    output:
        report("results/figures/{experiment}/animation.mp4", caption="../report/animation.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_animation.log",
    benchmark:
        "results/benchmarks/figures/{experiment}_animation.tsv"
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule objects:
    input:
        runs=experiment_runs,

    output:
        report("results/figures/{experiment}/objects.png", caption="../report/objects.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_objects.log",
    params:
        object=lambda w: config["experiments"][w.experiment]["object"],
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule drag:
    input:
        runs=experiment_criteria,

    output:
        report("results/figures/{experiment}/drag.png", caption="../report/drag.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_drag.log",
    conda:
        ENV
    script:
        "../../analysis/figures.py"

rule strouhal:
    input:
        runs="results/fidelity.csv",
    output:
        report("results/figures/strouhal.png", caption="../report/strouhal.rst",
               category="Figures"),
    log:
        "results/logs/figures/strouhal.log",
    conda:
        ENV
    script:
        "../../analysis/figures.py"


rule regime_map:
    input:
        runs="results/regime_map.csv",
    output:
        report("results/figures/regime_map.png", caption="../report/regime_map_figure.rst",
               category="Figures"),
    log:
        "results/logs/figures/regime_map.log",
    conda:
        ENV
    script:
        "../../analysis/figures.py"


rule refine:
    input:
        refine_input,
    output:
        "results/refined/{experiment}/{preset}.nc",
    log:
        "results/logs/refine/{experiment}_{preset}.log",
    benchmark:
        "results/benchmarks/refine/{experiment}_{preset}.tsv"
    params:
        command=lambda w, input, output: refine_command(w, input, output),
        code=ANALYSIS_CODE,
    conda:
        ENV
    script:
        "../../analysis/command.py"


rule refined_figure:
    input:
        runs="results/refined/{experiment}/{preset}.nc",
    output:
        report("results/figures/{experiment}/refined_{preset}.png",
               caption="../report/refined.rst", category="Figures", subcategory="{experiment}"),
        movie=report("results/figures/{experiment}/refined_{preset}.mp4",
                     caption="../report/refined.rst", category="Figures",
                     subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_refined_{preset}.log",
    conda:
        ENV
    script:
        "../../analysis/figures.py"


rule phyxel_study:
    output:
        "results/phyxels/modes.csv",
        "results/phyxels/zone.csv",
        "results/phyxels/tail.csv",
        report("results/phyxels/zone.png", caption="../report/phyxel_study.rst",
               category="Figures", subcategory="phyxels"),
    log:
        "results/logs/phyxel_study.log",
    benchmark:
        "results/benchmarks/phyxel_study.tsv"
    params:
        folder=lambda w, output: pathlib.Path(output[0]).parent,
        code=ANALYSIS_CODE,
    conda:
        ENV
    script:
        "../../analysis/phyxel_study.py"


rule speed_error_accuracy:
    output:
        expand("results/speed_error/parts/{table}.csv",
               table=["collision", "shear", "stability", "crowd", "hard", "scenes", "medium"]),
    log:
        "results/logs/speed_error_accuracy.log",
    benchmark:
        "results/benchmarks/speed_error_accuracy.tsv"
    params:
        folder=lambda w, output: pathlib.Path(output[0]).parent.parent,
        part="accuracy",
        code=STUDY_CODE,
    threads: 1             # times nothing: runs beside the simulations
    conda:
        ENV
    script:
        "../../analysis/speed_error.py"


rule speed_error_timing:
    output:
        "results/speed_error/parts/per_step.json",
        "results/speed_error/parts/scaling.csv",
        "results/speed_error/parts/needs.csv",
    log:
        "results/logs/speed_error_timing.log",
    benchmark:
        "results/benchmarks/speed_error_timing.tsv"
    params:
        folder=lambda w, output: pathlib.Path(output[0]).parent.parent,
        part="timing",
        code=STUDY_CODE,
    threads: workflow.cores    # alone on the machine: its timings are the costs
    conda:
        ENV
    script:
        "../../analysis/speed_error.py"


# the full profile's wake against the time step (analysis/speed_error.py, STREET_SCENE): four
# runs of 28,500 masses for 850 s, 60 min on two threads on the 2-core EPYC
STREET_STUDY = config["profile"] == "full"


rule speed_error_street:
    output:
        "results/speed_error/parts/street.csv",
    log:
        "results/logs/speed_error_street.log",
    benchmark:
        "results/benchmarks/speed_error_street.tsv"
    params:
        folder=lambda w, output: pathlib.Path(output[0]).parent.parent,
        part="street",
        code=STUDY_CODE,
    threads: workflow.cores
    conda:
        ENV
    script:
        "../../analysis/speed_error.py"


rule speed_error:
    input:
        rules.speed_error_accuracy.output,
        rules.speed_error_timing.output,
        rules.speed_error_street.output if STREET_STUDY else [],
    output:
        report("results/speed_error/summary.md", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/error_cost.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/stability.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/scaling.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/medium.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        *([report("results/speed_error/street.png", caption="../report/speed_error.rst",
                  category="Speed and accuracy")] if STREET_STUDY else []),
        expand("results/speed_error/{table}.csv",
               table=["collision", "shear", "stability", "crowd", "hard", "scaling", "needs",
                      "scenes", "medium"] + (["street"] if STREET_STUDY else [])),
    log:
        "results/logs/speed_error.log",
    params:
        folder=lambda w, output: pathlib.Path(output[0]).parent,
        part="summary",
    conda:
        ENV
    script:
        "../../analysis/speed_error.py"
