# The pass/fail table against the paper's claims, the minimal-model search table and the
# phenomena beside classical fluid dynamics.


localrules: tables, readme_numbers


rule tables:
    input:
        variants=run_files("results/criteria/{experiment}/{case}/seed{seed}.json", search=False),
        search=run_files("results/criteria/{experiment}/{case}/seed{seed}.json", search=True),
        same_box=[f"results/navier_stokes/{e}/{c}.json" for e, c in judged_wakes()],
    output:
        report("results/ingredients.csv", caption="../report/ingredients.rst",
               category="1. The answer"),
        report("results/minimal_models.csv", caption="../report/minimal_models.rst",
               category="Tables"),
        "results/minimal_models.md",
        "results/minimal_models.nc",
        report("results/minimal_search.csv", caption="../report/minimal_search.rst",
               category="Tables"),
        "results/minimal_search.md",
        report("results/fidelity.csv", caption="../report/fidelity.rst", category="Tables"),
        "results/fidelity.md",
        report("results/regime_map.csv", caption="../report/regime_map.rst", category="Tables"),
    log:
        "results/logs/tables.log",
        config="results/logs/tables.config.json",      # the config the tables were made from
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent,
    conda:
        ENV
    script:
        "../../analysis/tables.py"


# The numbers the README quotes from these results, beside them (docs/quoted_numbers.yaml)
rule readme_numbers:
    input:
        rules.tables.output,
        criteria=run_files("results/criteria/{experiment}/{case}/seed{seed}.json", search=False),
        readme="README.md",
        quotes="docs/quoted_numbers.yaml",
    output:
        report("results/readme_numbers.md", caption="../report/readme_numbers.rst",
               category="Tables"),
    log:
        "results/logs/readme_numbers.log",
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent,
    conda:
        ENV
    script:
        "../../analysis/readme_numbers.py"


# The Navier-Stokes answer of each judged wake's own box (its geometry, held U, bands) at the
# particle runs' measured Re: lattice Boltzmann, runs cached by geometry and Re.
rule same_box_wake:
    input:
        scene=scene_file,
        criteria=case_criteria,
    output:
        "results/navier_stokes/{experiment}/{case}.json",
    log:
        "results/logs/navier_stokes/{experiment}/{case}.log",
    benchmark:
        "results/benchmarks/navier_stokes/{experiment}/{case}.tsv"
    params:
        overrides=lambda w: RUNS[w.experiment, w.case]["overrides"],
        obstacle=lambda w: config["experiments"][w.experiment]["analysis"].get("obstacle", ""),
        resolutions=PROFILE.get("navier_stokes", {}).get("resolutions", [20]),
        flow_times=PROFILE.get("navier_stokes", {}).get("flow_times", 150),
        onset=PROFILE.get("navier_stokes", {}).get("onset"),
        cache="results/navier_stokes/cache",
        code=STUDY_CODE,
    conda:
        ENV
    script:
        "../../analysis/same_box.py"


# A street's numbers against the fluid's resolution (a profile's `convergence`: its cases, one
# resolution each, over the profile's seeds), beside each case's same box
rule convergence:
    input:
        criteria=lambda w: [f"results/criteria/{CONVERGENCE['experiment']}/{case}/seed{seed}.json"
                            for case in CONVERGENCE["cases"]
                            for seed in RUNS[CONVERGENCE["experiment"], case]["seeds"]],
        same_box=lambda w: [f"results/navier_stokes/{CONVERGENCE['experiment']}/{case}.json"
                            for case in CONVERGENCE["cases"]
                            if (CONVERGENCE["experiment"], case) in judged_wakes()],
    output:
        report("results/fidelity/convergence.csv", caption="../report/convergence.rst",
               category="Tables"),
        "results/fidelity/convergence.md",
        report("results/fidelity/convergence.png", caption="../report/convergence.rst",
               category="Figures"),
    log:
        "results/logs/convergence.log",
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent.parent,
        experiment=lambda w: CONVERGENCE["experiment"],
        cases=lambda w: CONVERGENCE["cases"],
        seeds=lambda w: RUNS[CONVERGENCE["experiment"], CONVERGENCE["cases"][0]]["seeds"],
    conda:
        ENV
    script:
        "../../analysis/convergence.py"


# Which ingredient moves a street's St (a profile's `st_split`: cases that each differ from
# another in one thing), each St over its own same box
rule st_split:
    input:
        criteria=lambda w: [f"results/criteria/{ST_SPLIT['experiment']}/{case}/seed{seed}.json"
                            for case in split_cases()
                            for seed in RUNS[ST_SPLIT["experiment"], case]["seeds"]],
        same_box=lambda w: [f"results/navier_stokes/{ST_SPLIT['experiment']}/{case}.json"
                            for case in split_cases()],
    output:
        report("results/fidelity/st_split.csv", caption="../report/st_split.rst",
               category="Tables"),
        "results/fidelity/st_split.md",
        report("results/fidelity/st_split.png", caption="../report/st_split.rst",
               category="Figures"),
    log:
        "results/logs/st_split.log",
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent.parent,
        experiment=lambda w: ST_SPLIT["experiment"],
        changes=lambda w: ST_SPLIT["changes"],
        seeds=lambda w: RUNS[ST_SPLIT["experiment"], split_cases()[0]]["seeds"],
    conda:
        ENV
    script:
        "../../analysis/st_split.py"


# The Re curve's cases share one fluid: their flow curves fitted as one, and each case's Re
# from that fit
rule one_flow_curve:
    input:
        lambda w: [f"results/criteria/{REYNOLDS_CURVE['experiment']}/{case}/seed{seed}.json"
                   for case in curve_cases()
                   for seed in RUNS[REYNOLDS_CURVE['experiment'], case]['seeds']],
    output:
        "results/fidelity/one_flow_curve.json",
    log:
        "results/logs/one_flow_curve.log",
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent.parent,
        experiment=lambda w: REYNOLDS_CURVE["experiment"],
        cases=lambda w: curve_cases(),
        seeds=lambda w: RUNS[REYNOLDS_CURVE["experiment"], curve_cases()[0]]["seeds"],
    conda:
        ENV
    script:
        "../../analysis/one_flow_curve.py"


# Each Re curve case's same box again at the one flow curve's Re (its onset is the box's own)
use rule same_box_wake as same_box_wake_one_curve with:
    input:
        scene=scene_file,
        criteria=case_criteria,
        one_curve=rules.one_flow_curve.output[0],
    output:
        "results/navier_stokes/{experiment}/{case}.one_curve.json",
    log:
        "results/logs/navier_stokes/{experiment}/{case}.one_curve.log",
    benchmark:
        "results/benchmarks/navier_stokes/{experiment}/{case}.one_curve.tsv"
    params:
        onset=None,


# A wake against Re (a profile's `reynolds_curve`: one wake at several U), each case beside its
# same box at its own Re and at the one flow curve's, and the onset of shedding against the
# box's
rule reynolds_curve:
    input:
        criteria=lambda w: [f"results/criteria/{REYNOLDS_CURVE['experiment']}/{case}/seed{seed}.json"
                            for case in curve_cases()
                            for seed in RUNS[REYNOLDS_CURVE["experiment"], case]["seeds"]],
        same_box=lambda w: [f"results/navier_stokes/{REYNOLDS_CURVE['experiment']}/{case}.json"
                            for case in curve_cases()],
        same_box_one_curve=lambda w: [
            f"results/navier_stokes/{REYNOLDS_CURVE['experiment']}/{case}.one_curve.json"
            for case in curve_cases()],
        one_curve=rules.one_flow_curve.output[0],
    output:
        report("results/fidelity/reynolds_curve.csv", caption="../report/reynolds_curve.rst",
               category="Tables"),
        "results/fidelity/reynolds_curve.md",
        report("results/fidelity/reynolds_curve.png", caption="../report/reynolds_curve.rst",
               category="Figures"),
    log:
        "results/logs/reynolds_curve.log",
    params:
        results=lambda w, output: pathlib.Path(output[0]).parent.parent,
        experiment=lambda w: REYNOLDS_CURVE["experiment"],
        cases=lambda w: curve_cases(),
        seeds=lambda w: RUNS[REYNOLDS_CURVE["experiment"], curve_cases()[0]]["seeds"],
    conda:
        ENV
    script:
        "../../analysis/reynolds_curve.py"


# The Navier-Stokes reference validated on Schäfer & Turek's benchmarks at 20, 40 and 80 cells
# across D (mifluid.study.lattice_boltzmann): not in `all`, about 25 min on one core:
#   snakemake --cores 1 results/fidelity/schafer_turek.md
rule schafer_turek:
    output:
        "results/fidelity/schafer_turek.csv",
        "results/fidelity/schafer_turek.md",
    log:
        "results/logs/schafer_turek.log",
    benchmark:
        "results/benchmarks/schafer_turek.tsv"
    params:
        resolutions=[20, 40, 80],
        code=STUDY_CODE,
    conda:
        ENV
    script:
        "../../analysis/schafer_turek.py"
