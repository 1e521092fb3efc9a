# Figures per experiment: chronograms, vorticity with the detected cores, Strouhal spectra;
# for the reactive scenes (E5) animations, the object's path and load, drag against speed.


def experiment_runs(wildcards):
    return [f"results/runs/{wildcards.experiment}/{case}/seed{RUNS[e, case]['seeds'][0]}.nc"
            for (e, case), run in RUNS.items()
            if e == wildcards.experiment and run["simplification"] is None]


rule chronogram:
    input:
        experiment_runs,
    output:
        report("results/figures/{experiment}/chronogram.png", caption="../report/chronogram.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_chronogram.log",
    shell:
        "{PY} analysis/figures.py chronogram {output} {input} > {log} 2>&1"


rule vorticity:
    input:
        experiment_runs,
    output:
        report("results/figures/{experiment}/vorticity.png", caption="../report/vorticity.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_vorticity.log",
    shell:
        "{PY} analysis/figures.py vorticity {output} {input} > {log} 2>&1"


rule spectra:
    input:
        experiment_runs,
    output:
        report("results/figures/{experiment}/spectra.png", caption="../report/spectra.rst",
               category="Figures", subcategory="{experiment}"),
    params:
        obstacle=lambda w: config["experiments"][w.experiment]["analysis"]["obstacle"],
        code=ANALYSIS_CODE,
    log:
        "results/logs/figures/{experiment}_spectra.log",
    shell:
        "{PY} analysis/figures.py spectra {output} {input} --obstacle {params.obstacle} > {log} 2>&1"


rule animation:
    input:
        experiment_runs,
    output:
        report("results/figures/{experiment}/animation.gif", caption="../report/animation.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_animation.log",
    shell:
        "{PY} analysis/figures.py animation {output} {input} > {log} 2>&1"


rule objects:
    input:
        experiment_runs,
    output:
        report("results/figures/{experiment}/objects.png", caption="../report/objects.rst",
               category="Figures", subcategory="{experiment}"),
    params:
        group=lambda w: config["experiments"][w.experiment]["object"],
    log:
        "results/logs/figures/{experiment}_objects.log",
    shell:
        "{PY} analysis/figures.py objects {output} {input} --object {params.group} > {log} 2>&1"


rule drag:
    input:
        lambda w: [path.replace("/runs/", "/criteria/").replace(".nc", ".json")
                   for path in experiment_runs(w)],
    output:
        report("results/figures/{experiment}/drag.png", caption="../report/drag.rst",
               category="Figures", subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_drag.log",
    shell:
        "{PY} analysis/figures.py drag {output} {input} > {log} 2>&1"


def refinement(w):
    return config["experiments"][w.experiment]["refine"]


rule refine:
    input:
        lambda w: f"results/runs/{w.experiment}/{refinement(w)['variant']}/"
                  f"seed{PROFILE['seeds'][0]}.nc",
    output:
        "results/refined/{experiment}/{preset}.nc",
    params:
        groups=lambda w: (" ".join(["--groups"] + refinement(w)["groups"])
                          if "groups" in refinement(w) else ""),
        resolution=lambda w: refinement(w).get("resolution", 240),
        rate=lambda w: refinement(w).get("rate", 100),
        code=ANALYSIS_CODE,
    log:
        "results/logs/refine/{experiment}_{preset}.log",
    shell:
        "{PY} -m mifluid.cli refine {input} -o {output} --preset {wildcards.preset} "
        "--resolution {params.resolution} --rate {params.rate} {params.groups} > {log} 2>&1"


rule refined_figure:
    input:
        "results/refined/{experiment}/{preset}.nc",
    output:
        strip=report("results/figures/{experiment}/refined_{preset}.png",
                     caption="../report/refined.rst", category="Figures",
                     subcategory="{experiment}"),
        movie=report("results/figures/{experiment}/refined_{preset}.gif",
                     caption="../report/refined.rst", category="Figures",
                     subcategory="{experiment}"),
    log:
        "results/logs/figures/{experiment}_refined_{preset}.log",
    shell:
        "({PY} analysis/figures.py refined {output.strip} {input} && "
        "{PY} -m mifluid.cli render {input} -o {output.movie} --oversample 2) > {log} 2>&1"


rule phyxel_study:
    output:
        "results/phyxels/modes.csv",
        "results/phyxels/zone.csv",
        "results/phyxels/tail.csv",
        report("results/phyxels/zone.png", caption="../report/phyxel_study.rst",
               category="Figures", subcategory="phyxels"),
    params:
        code=ANALYSIS_CODE,
    log:
        "results/logs/phyxel_study.log",
    shell:
        "{PY} analysis/phyxel_study.py results/phyxels > {log} 2>&1"


rule speed_error:
    output:
        report("results/speed_error/summary.md", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/error_cost.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/stability.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        report("results/speed_error/scaling.png", caption="../report/speed_error.rst",
               category="Speed and accuracy"),
        expand("results/speed_error/{table}.csv",
               table=["collision", "shear", "stability", "crowd", "hard", "scaling", "needs",
                      "scenes"]),
    params:
        code=ENGINE_CODE,
    threads: workflow.cores
    log:
        "results/logs/speed_error.log",
    shell:
        "{PY} analysis/speed_error.py results/speed_error --profile {config[profile]} > {log} 2>&1"
