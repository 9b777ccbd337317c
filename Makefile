# The two commands of the README: `make demo` and `make test`. Both create .venv when it is missing.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: setup demo test lint typecheck unit gaits bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev,ray]'
	touch $(STAMP)

demo: setup
	$(BIN)/gaitlab demo

lint: setup
	$(BIN)/ruff check gaitlab controllers runtime tests
	$(BIN)/ruff format --check gaitlab controllers runtime tests

typecheck: setup
	$(BIN)/mypy gaitlab controllers runtime

unit: setup
	$(BIN)/python -m pytest -q

# The shipped gaits must keep their margins and walk in MuJoCo as planned: check them all (--simulate),
# then export every table.
gaits: setup
	$(BIN)/gaitlab check gaits/ --simulate --jobs 2 --no-progress
	$(BIN)/gaitlab export gaits/ --out build/tables --jobs 2 --no-progress
	$(BIN)/gaitlab retime gaits/ --out build/tables

test: lint typecheck unit gaits

bench: setup
	$(BIN)/python -m pytest -q -s -o addopts='' tests/bench

clean:
	rm -rf $(VENV) reports/*/ .mypy_cache .pytest_cache .ruff_cache
