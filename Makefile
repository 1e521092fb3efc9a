# Two commands on a fresh machine:  `make run`  and  `make test`.
# Both create the virtual environment .venv with the pinned dependencies first.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin

.PHONY: run test phenomena test-all bench docs install-check clean

# constraints.txt pins every package installed, the dependencies' dependencies too; the run
# needs the workflow's packages, the tests and the bench theirs as well (LAMMPS, MPI, readers)
PIP_INSTALL := $(BIN)/python -m pip install --quiet --no-compile -c constraints.txt
# pip byte-compiles on one core (20 s of the setup's 44 s here); compileall uses every core,
# and compiles mifluid's own modules too (an editable install's are not: with
# PYTHONDONTWRITEBYTECODE set, each job compiled them again, 0.2 s)
COMPILE := $(BIN)/python -m compileall -q -j 0 src \
	$$($(BIN)/python -c 'import sysconfig as s; print(*{s.get_path("purelib"), s.get_path("platlib")})')

$(VENV)/.installed: pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet pip==26.3
	$(PIP_INSTALL) -e '.[workflow]'
	$(COMPILE)
	touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(PIP_INSTALL) -e '.[test]'
	$(COMPILE)
	touch $@

## run: the main job: the minimal-model workflow on the quick profile (tables, figures, report)
run: $(VENV)/.installed
	$(BIN)/snakemake --cores 2 --keep-going
	$(BIN)/snakemake --cores 2 --report results/report.html
	@cat results/minimal_models.md
	@head -n 1 results/readme_numbers.md

## test: the default test suite (long runs are marked slow and excluded)
test: $(VENV)/.installed-test
	MIFLUID_REQUIRE_LAMMPS=1 $(BIN)/python -m pytest -n auto --dist loadfile --durations=15

## phenomena: the phenomenon suite: each variant of the quick profile against config/expected.yaml
phenomena: $(VENV)/.installed-test
	$(BIN)/python -m pytest -m phenomena -n auto

## test-all: every test, the slow ones and the phenomenon suite too (the whole small workflow, its studies)
test-all: $(VENV)/.installed-test
	MIFLUID_REQUIRE_LAMMPS=1 $(BIN)/python -m pytest -m ''

## bench: speed against LAMMPS and numpy, written to results/benchmark.csv
bench: $(VENV)/.installed-test
	$(BIN)/mifluid bench

## docs: regenerate the scene reference page from the schema
docs: $(VENV)/.installed
	$(BIN)/python -c "from mifluid.scene import scene_reference; print(scene_reference(), end='')" > docs/scenes.md

## install-check: plain pip (no pins) into a fresh venv of every Python 3.11+ here, beside an
## unrelated scientific stack, then pip check and a short run (minutes: it downloads)
PYTHONS ?= python3.11 python3.12 python3.13
install-check:
	@for py in $(PYTHONS); do \
	  dir=$$(mktemp -d); \
	  $$py -m venv $$dir/venv && \
	  $$dir/venv/bin/python -m pip install --quiet . scikit-learn astropy h5py && \
	  $$dir/venv/bin/python -m pip check && \
	  (cd $$dir && venv/bin/mifluid run $(CURDIR)/config/scenes/example.yaml \
	     --set duration=0.05 -o ex.nc) && echo "$$py: installed, consistent, ran" || \
	  { echo "$$py: FAILED"; rm -rf $$dir; exit 1; }; \
	  rm -rf $$dir; \
	done

clean:
	rm -rf $(VENV) results .pytest_cache .snakemake
