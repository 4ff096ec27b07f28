# The two commands of the README's quick start: `make run` and `make test`.
# Each creates .venv when it is missing and (re)installs the project into it
# whenever pyproject.toml changes.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# Offscreen rendering on the CPU: EGL through Mesa (see README, "System packages").
export MUJOCO_GL ?= egl

.PHONY: run test test-fast clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test,rl]"
	touch $(STAMP)

## run: play the default headless match and write its outputs and its video under runs/default
run: $(STAMP)
	$(BIN)/switchsim run --out runs/default --video runs/default/match.mp4

# The suite runs on every CPU core (pytest-xdist, `-n auto`): each test is a process of its own
# state, and the long match tests would otherwise leave one core idle. `PYTEST_WORKERS=0` runs
# it in this process, one test after another.
PYTEST_WORKERS ?= auto

## test: the whole test suite, slow tests included, on every core
test: $(STAMP)
	$(BIN)/python -m pytest -q -m "slow or not slow" -n $(PYTEST_WORKERS)

## test-fast: the suite without the tests marked slow
test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not slow" -n $(PYTEST_WORKERS)

clean:
	rm -rf $(VENV) runs .pytest_cache
