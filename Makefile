# Two entry points for a fresh machine (plain Python >= 3.11 with venv and pip; no conda):
#   make reproduce   set up .venv and run the full paper reproduction (snakemake -c2)
#   make test        set up .venv and run the test suite
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
CORES  ?= 2
# Jobs started by Snakemake (locally or through SLURM) find the venv's python first.
export PATH := $(CURDIR)/$(BIN):$(PATH)

.PHONY: setup reproduce studies league test test-fast bench lint constraints clean

# The example solver plugin (examples/ikbench-de, docs/solvers.md) is installed beside ikbench:
# the plugin tests and config/plugin-test.yaml run it. The packages are installed by uv (itself
# pinned in constraints.txt, installed by the venv's pip): the same versions as pip would take,
# in ~40 s instead of ~90 s on two cores (docs/costs.md, "Setting up"). --compile-bytecode
# writes every .pyc at install time, as pip does, so that no process compiles a library's
# sources again (where PYTHONDONTWRITEBYTECODE is set, none would be written later).
$(BIN)/ikbench: pyproject.toml constraints.txt examples/ikbench-de/pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet -c constraints.txt uv
	$(BIN)/uv pip install --python $(BIN)/python --quiet --compile-bytecode -c constraints.txt \
		-e '.[test,slurm,peers,robots]' -e examples/ikbench-de
	touch $@

setup: $(BIN)/ikbench

reproduce: setup
	$(BIN)/snakemake -c$(CORES)

studies: setup
	$(BIN)/snakemake -c$(CORES) studies

league: setup
	$(BIN)/snakemake -c$(CORES) league

# pytest-xdist workers, each taking whole test files, so that a module's shared workflow run is
# made once: one per core and one more for the SLURM module, which mostly waits on the
# cluster's polling. tests/conftest.py puts the end-to-end modules first, and
# --no-loadscope-reorder keeps that order (xdist otherwise sorts the files by their number of
# tests, which sent the three-test SLURM module and the plugin workflow last).
TEST_WORKERS ?= $(shell echo $$(( $(CORES) + 1 )))
XDIST := -n $(TEST_WORKERS) --dist loadfile --no-loadscope-reorder

test: setup
	$(BIN)/pytest -q $(XDIST)

test-fast: setup
	$(BIN)/pytest -q $(XDIST) -m "not workflow and not slurm"

bench: setup
	$(BIN)/python benchmarks/bench.py

# Style and workflow lint (run by CI before the tests); the only accepted snakemake --lint
# findings are listed, each with its reason, in workflow/lint-exceptions.yaml.
lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/snakefmt --check Snakefile workflow/rules
	$(BIN)/python .ci/snakemake-lint workflow/lint-exceptions.yaml

# Re-pin constraints.txt to what the current venv holds (after a deliberate upgrade).
constraints: setup
	{ sed -n '1,2p' constraints.txt; $(BIN)/uv pip freeze --python $(BIN)/python --exclude-editable \
		| grep -Ev '^(ikbench|pip|setuptools)=='; } > constraints.txt.new
	mv constraints.txt.new constraints.txt

clean:
	find results report -mindepth 1 -maxdepth 1 ! -name README.md -exec rm -rf {} +
	rm -rf .snakemake
