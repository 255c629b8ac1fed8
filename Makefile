# semantic_map — build, test and demo. `make setup` makes .venv/ in the repo root from the lock.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
LOCK := requirements/lock.txt
CORE_LOCK := requirements/core.txt
LOCK_TOOLS := .venv-tools
LATEST := .venv-latest

.PHONY: setup lock test-latest test lint typecheck unit demo bench clean

setup: $(STAMP)

# The exact versions of requirements/lock.txt (extras `all` + `dev`), then the package itself without deps.
$(STAMP): $(LOCK) pyproject.toml
	@bash tools/ensure_system_deps.sh
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -r $(LOCK)
	$(PY) -m pip install --quiet --no-deps -e .
	@touch $(STAMP)

# Re-resolve both locks from pyproject.toml's ranges (newest releases inside them), with a pinned uv.
lock:
	@test -x $(LOCK_TOOLS)/bin/uv || { $(PYTHON) -m venv $(LOCK_TOOLS) && $(LOCK_TOOLS)/bin/pip install --quiet 'uv>=0.13,<0.14'; }
	$(LOCK_TOOLS)/bin/uv pip compile pyproject.toml --extra all --extra dev --python-version 3.11 \
	  --custom-compile-command 'make lock' --quiet -o $(LOCK)
	$(LOCK_TOOLS)/bin/uv pip compile pyproject.toml --constraint $(LOCK) --python-version 3.11 \
	  --custom-compile-command 'make lock' --quiet -o $(CORE_LOCK)

# By hand, to find the next break early: today's newest releases, ignoring pyproject's upper bounds.
test-latest:
	@bash tools/ensure_system_deps.sh
	rm -rf $(LATEST) && $(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/pip install --quiet --upgrade $$($(PYTHON) tools/unbounded_requirements.py all dev)
	$(LATEST)/bin/pip install --quiet --no-deps -e .
	$(LATEST)/bin/pip list --format=freeze > $(LATEST)/versions.txt
	$(LATEST)/bin/ruff check semantic_map tools tests && $(LATEST)/bin/mypy && $(LATEST)/bin/pytest -q

lint: setup
	$(VENV)/bin/ruff check semantic_map tools tests

typecheck: setup
	$(VENV)/bin/mypy

unit: setup
	$(VENV)/bin/pytest -q

test: lint typecheck unit

demo: setup
	$(PY) -m semantic_map.demo

bench: setup
	$(PY) tools/bench_map.py

clean:
	rm -rf $(VENV) $(LATEST) $(LOCK_TOOLS) build *.egg-info .pytest_cache .mypy_cache .ruff_cache
