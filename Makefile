# squeal-delay: the two commands a new machine needs are `make report` and `make test`.
SHELL := /bin/bash
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
REQUIREMENTS := -r envs/requirements.txt -r envs/requirements-test.txt -c envs/constraints.txt
CORES ?= all
# pytest workers of make test (pytest-xdist; each test module stays on one worker, so its fixtures are made once;
# one BLAS thread each, so that two workers do not run four threads on two cores)
TEST_WORKERS ?= 2
# config files of your own, in override order: checked by squeal-delay check-config before Snakemake reads them
# (Snakemake reads --configfile first, and waits for ever on a FIFO)
CONFIG ?=
CONFIGFILES := $(foreach f,$(CONFIG),--configfile $(f))
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: setup report docs test test-fast test-slurm lint format check-repro bench lock clean

setup: $(STAMP) ## create .venv with the pinned environment and install the package

$(STAMP): envs/requirements.txt envs/requirements-test.txt envs/constraints.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info[:2] >= (3, 11) else "Python >= 3.11 is needed; set PYTHON=/path/to/python3.11")'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check pip==25.3 setuptools==80.9.0 uv==0.13.15
	@# uv installs the same pinned set as pip in a third of the time (with .pyc, as pip writes them); pip where uv
	@# cannot (its own index settings: uv reads PyPI, not pip.conf)
	$(BIN)/uv pip install --quiet --compile-bytecode --python $(BIN)/python $(REQUIREMENTS) \
	  || { echo "uv could not install the environment; pip installs it"; $(BIN)/python -m pip install --quiet --disable-pip-version-check $(REQUIREMENTS); }
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $(STAMP)

report: setup ## run the whole pipeline (CONFIG="a.yaml b.yaml": your config files, checked first); the report is results/report/report.html
	$(if $(strip $(CONFIG)),$(BIN)/squeal-delay check-config $(CONFIG))
	$(BIN)/snakemake --cores $(CORES) $(CONFIGFILES)
	$(BIN)/snakemake --report results/report/provenance.html $(CONFIGFILES)
	@echo "Report: $(abspath results/report/report.html) (provenance: results/report/provenance.html)"

lint: setup ## ruff, snakefmt and snakemake --lint
	$(BIN)/ruff check src tests workflow benchmarks
	$(BIN)/ruff format --check src tests workflow benchmarks
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/snakemake --lint

format: setup
	$(BIN)/ruff check --fix src tests workflow benchmarks
	$(BIN)/ruff format src tests workflow benchmarks
	$(BIN)/snakefmt Snakefile workflow/rules

test: setup lint docs ## lint, the documentation site, the test suite, then two clean pipeline builds compared byte for byte
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -n $(TEST_WORKERS) --dist loadfile --durations=15
	$(BIN)/python tests/reproducibility_check.py

docs: setup ## the documentation site (docs/*.md and the API from the docstrings) into results/docs; warnings fail
	rm -rf results/docs
	$(BIN)/python -m sphinx -E -W --keep-going -q -b html -d .snakemake/docs-doctrees docs results/docs
	@echo "Documentation: $(abspath results/docs/index.html)"

test-fast: setup ## the edit-test loop: ruff, then the tests not marked slow (under a minute); make test runs all
	$(BIN)/ruff check src tests workflow benchmarks
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $(BIN)/python -m pytest -q -m "not slow and not slurm" -p no:cacheprovider -n $(TEST_WORKERS) --dist loadfile

bench: setup ## benchmarks (installs the pinned peers of envs/requirements-bench.txt); results/benchmarks/
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -r envs/requirements-bench.txt -c envs/constraints.txt
	$(BIN)/python benchmarks/bench_charts.py
	$(BIN)/python benchmarks/bench_engine.py
	$(BIN)/python benchmarks/bench_maps.py
	$(BIN)/python benchmarks/bench_modes.py
	$(BIN)/python benchmarks/bench_campaign.py
	$(BIN)/python benchmarks/bench_orbits.py
	$(BIN)/python benchmarks/bench_coupled_engine.py
	$(BIN)/python benchmarks/bench_noise.py
	$(BIN)/python benchmarks/bench_rebuild.py

test-slurm: setup ## the map through a single-node SLURM cluster started (and stopped) here; needs root
	tests/slurm/cluster.sh start
	SQUEAL_SLURM_CLUSTER=1 $(BIN)/python -m pytest -m slurm -v tests/test_slurm.py; status=$$?; tests/slurm/cluster.sh stop; exit $$status

check-repro: setup
	$(BIN)/python tests/reproducibility_check.py

lock: ## re-resolve envs/constraints.txt from envs/requirements.txt and requirements-test.txt in a scratch venv
	rm -rf .lock-venv && $(PYTHON) -m venv .lock-venv
	.lock-venv/bin/python -m pip install --quiet pip==25.3 && .lock-venv/bin/python -m pip install --quiet -r envs/requirements.txt -r envs/requirements-test.txt
	{ sed -n '1,2p' envs/constraints.txt; .lock-venv/bin/python -m pip freeze --all | grep -viE '^(pip|setuptools|wheel)=='; } > envs/constraints.txt.new
	mv envs/constraints.txt.new envs/constraints.txt && rm -rf .lock-venv

clean: ## remove every generated output under results/ (keeps results/README.md and .venv)
	find results -mindepth 1 -maxdepth 1 ! -name README.md -exec rm -rf {} +
	rm -rf .snakemake
