# djir: one entry point for everything. `make demo` sets up and runs the demo against the
# built-in emulator; `make test` sets up and runs every test suite (what CI runs).

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# The firmware package managers' tools (PlatformIO, ESP-IDF component manager) live apart
# from .venv: they pin their own versions of click, rich, pydantic, ...
FWVENV := .venv-firmware
FWSTAMP := $(FWVENV)/.installed

.PHONY: all sysdeps setup firmware-tools firmware-packages demo test test-python lint test-c vectors gen bench clean

all: test

$(STAMP): python/pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e 'python[dev,ros2]'
	touch $(STAMP)

setup: $(STAMP)

$(FWSTAMP): tools/firmware/requirements.txt
	$(PYTHON) -m venv $(FWVENV)
	$(FWVENV)/bin/python -m pip install --quiet --upgrade pip
	$(FWVENV)/bin/python -m pip install --quiet -r tools/firmware/requirements.txt
	touch $(FWSTAMP)

firmware-tools: $(FWSTAMP)

## The firmware packages (docs/firmware.md) in build/firmware: the PlatformIO library
## tarball, the ESP-IDF component archive and the Arduino library zip, all from c/.
firmware-packages: firmware-tools setup
	mkdir -p build/firmware
	$(FWVENV)/bin/python tools/firmware/pio_pack.py c -o build/firmware
	cd c && ../$(FWVENV)/bin/compote component pack --name djir --dest-dir ../build/firmware
	$(PY) tools/firmware/make_arduino_library.py build/firmware

## System packages (compilers, cmake, tshark, ...): installed with apt-get as root or through
## sudo; otherwise one line names what is missing and how to install it (README, Prerequisites).
## The list is tools/system-packages.txt.
sysdeps:
	@tools/install-system-deps.sh

## The README's main command: the emulator plus a scripted session against it.
demo: setup
	$(VENV)/bin/djir demo

## The README's test command: system packages, lint (Python and C format), types, Python
## tests (the cross-language ones in python/tests/c included), the C suite.
test: sysdeps setup firmware-tools lint test-python test-c

lint: setup
	cd python && ../$(VENV)/bin/ruff check src tests tools ../tools ../examples ../bench ../docs/snippets
	cd python && ../$(VENV)/bin/ruff format --check src tests tools ../tools ../examples ../bench ../docs/snippets
	cd python && ../$(VENV)/bin/mypy
	sh c/tools/format_check.sh

# pytest exits 5 when it collects nothing; that fails this target like any other error.
test-python: setup
	cd python && ../$(PY) -m pytest -q

## C library: build, vectors, sanitizers, fuzz smoke, cross-compile (see c/README.md). Its
## pytest part (python/tests/c) already ran in test-python, so this is `make -C c check`.
test-c:
	@if [ -f c/CMakeLists.txt ]; then $(MAKE) -C c check PYTHON=$(abspath $(PY)); else echo "c/: no C library yet"; fi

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
	rm -rf $(VENV) $(FWVENV) build c/build
