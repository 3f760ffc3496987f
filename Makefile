# djir: one entry point for everything. `make demo` sets up and runs the demo against the
# built-in emulator; `make test` sets up and runs every test suite (what CI runs).

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: all setup demo test test-python lint test-c vectors gen bench clean

all: test

$(STAMP): python/pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e 'python[test,ros2]'
	touch $(STAMP)

setup: $(STAMP)

## The README's main command: the emulator plus a scripted session against it.
demo: setup
	$(VENV)/bin/djir demo

## The README's test command: lint (Python and C format), types, Python tests, C tests.
test: setup lint test-python test-c

lint: setup
	cd python && ../$(VENV)/bin/ruff check src tests tools ../examples ../bench ../docs/snippets
	cd python && ../$(VENV)/bin/ruff format --check src tests tools ../examples ../bench ../docs/snippets
	cd python && ../$(VENV)/bin/mypy
	sh c/tools/format_check.sh

# pytest exits 5 when it collects nothing; that fails this target like any other error.
test-python: setup
	cd python && ../$(PY) -m pytest -q

## C library: build, vectors, sanitizers, fuzz smoke, cross-compile (see c/README.md).
test-c:
	@if [ -f c/CMakeLists.txt ]; then $(MAKE) -C c test PYTHON=$(abspath $(PY)); else echo "c/: no C library yet"; fi

## Regenerate the code and tables derived from the declaration (python/src/djir/protocol/spec.py);
## python/tests/protocol/test_declaration.py fails while a generated file is stale.
gen: setup
	$(PY) python/tools/codegen.py

## Regenerate vectors/*.json from the Python reference (review the diff, then commit).
vectors: setup
	$(PY) python/tools/gen_vectors.py vectors
	$(PY) python/tools/gen_motion_vectors.py vectors

bench: setup
	$(PY) bench/run.py

clean:
	rm -rf $(VENV) build c/build
