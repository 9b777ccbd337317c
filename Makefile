# The two commands of the README: `make demo` and `make test`. Both create .venv when it is missing.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
SYSTEM_STAMP := $(VENV)/.system-packages
SYSTEM_PACKAGES := stress-ng

.PHONY: setup demo test lint typecheck unit gaits bench clean

setup: $(STAMP)

# Debian packages the tests use (stress-ng: the CPU load of the control-loop timing tests). Needs
# root and apt-get (CI and the project's machines have both); elsewhere install them by hand. Only
# `make test` needs them; `make demo` does not.
$(SYSTEM_STAMP): $(STAMP)
	@command -v stress-ng >/dev/null || { command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ] \
		&& { apt-get install -y --no-install-recommends $(SYSTEM_PACKAGES) >/dev/null 2>&1 \
		|| { apt-get update -qq && apt-get install -y -qq --no-install-recommends $(SYSTEM_PACKAGES) >/dev/null; }; } \
		|| { echo "make setup: cannot install $(SYSTEM_PACKAGES) (needs root and apt-get): install it by hand" >&2; exit 1; }; }
	touch $(SYSTEM_STAMP)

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

# Two workers: the suite is CPU-bound, and CI has 2 cores (pytest alone runs it serially). Tests marked
# xdist_group("ray") run on one worker, one at a time; the tests of a module that share a module-scoped
# fixture run on one worker too (tests/conftest.py), so that the fixture is built once. The 30 slowest
# tests are printed, to keep the suite within its 15 minutes.
unit: setup $(SYSTEM_STAMP)
	$(BIN)/python -m pytest -q -n 2 --dist loadgroup --durations=30

# The shipped gaits must keep their margins and walk in MuJoCo as planned: check them all (--simulate),
# then export every table, each robot's into its own folder (their gaits share names).
gaits: setup
	$(BIN)/gaitlab check gaits/ --simulate --jobs 2 --no-progress
	$(BIN)/gaitlab export gaits/tulip --out build/tables --jobs 2 --no-progress
	$(BIN)/gaitlab retime gaits/tulip --out build/tables
	$(BIN)/gaitlab export gaits/kestrel --out build/tables/kestrel --jobs 2 --no-progress
	$(BIN)/gaitlab retime gaits/kestrel --out build/tables/kestrel

test: lint typecheck unit gaits

bench: setup $(SYSTEM_STAMP)
	$(BIN)/python -m pytest -q -s -o addopts='' tests/bench

clean:
	rm -rf $(VENV) reports/*/ .mypy_cache .pytest_cache .ruff_cache
