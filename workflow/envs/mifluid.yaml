# The one environment of every rule, for `snakemake --software-deployment-method conda` (a
# cluster without the project's .venv). Locally, `make run` uses the pinned .venv instead.
# Paths are relative to this file: the project installed with the pins of constraints.txt.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -c ../../constraints.txt
      - -e ../..
