# The README's two commands: `make repro` (the main job) and `make test`.
# Both create .venv when it is missing or stale (pyproject.toml changed, python gone).
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
HASH   := $(shell sha256sum pyproject.toml | cut -c1-16)
STAMP  := $(VENV)/.installed-$(HASH)
export DVC_NO_ANALYTICS := 1
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: install repro test bench bench-sb3-env clean-venv

install: $(STAMP)

$(STAMP): pyproject.toml
	@if ! $(PY) -c "import sys" >/dev/null 2>&1; then rm -rf $(VENV) && $(PYTHON) -m venv $(VENV); fi
	$(PY) -m pip install -q -e ".[dev]"
	@rm -f $(VENV)/.installed-*
	@touch $@

repro: $(STAMP)
	$(VENV)/bin/mlddpg collect

test: $(STAMP)
	$(PY) -m pytest -q

bench: $(STAMP) bench-sb3-env
	$(PY) benchmarks/bench.py

clean-venv:
	rm -rf $(VENV)

# Stable-Baselines3 for the learning benchmark, in its own venv (not a project dependency).
bench-sb3-env: benchmarks/.venv-sb3/bin/python
benchmarks/.venv-sb3/bin/python:
	$(PYTHON) -m venv benchmarks/.venv-sb3
	benchmarks/.venv-sb3/bin/pip install -q torch==2.13.0 stable-baselines3==2.9.2 gymnasium==1.4.0
