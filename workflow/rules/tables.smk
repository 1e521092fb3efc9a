# The pass/fail table against the paper's claims, the minimal-model search table and the
# phenomena beside classical fluid dynamics.


localrules: tables


rule tables:
    input:
        variants=run_files("results/criteria/{experiment}/{case}/seed{seed}.json", search=False),
        search=run_files("results/criteria/{experiment}/{case}/seed{seed}.json", search=True),
    output:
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
