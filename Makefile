# Quick start: `make run` and `make test`. Both create .venv on first use and install the
# project into it; the install is redone only when pyproject.toml changes.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
CONFIG ?= config/tasks/tray_assembly.yaml
ROOMS := app behaviors vision devices sim_cell planners
# The suite takes a few minutes; past this it has hung: SIGUSR1 prints every thread's stack
# (tests/leak_guard.py), and the run is killed a minute later.
TEST_TIMEOUT_S ?= 2400

# numpy picks its SIMD kernels by CPU (AVX2 or AVX-512 on x86-64), and their last-bit
# differences grow over a simulated grasp into another outcome on a few marginal trials. The
# suite runs numpy's AVX2 kernels on every x86-64 machine, so a seeded test gives one result.
NUMPY_SIMD := $(if $(filter x86_64,$(shell uname -m)),NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL AVX512_SPR")

.PHONY: run test typecheck lint bench clean system-deps

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev,viewer]'
	touch $(STAMP)

run: $(STAMP)
	$(BIN)/scoopcell run $(CONFIG)

# System packages the tests need, installed when missing and apt-get can (as root), otherwise
# named: libusb-1.0 (pyrealsense2 loads it) and headless Chromium with its driver (the operator
# panel's browser tests).
system-deps:
	@missing=""; \
	ldconfig -p | grep -q 'libusb-1.0.so.0' || missing="$$missing libusb-1.0-0"; \
	command -v chromium >/dev/null || missing="$$missing chromium"; \
	command -v chromedriver >/dev/null || missing="$$missing chromium-driver"; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing$$missing (system packages the tests need)"; \
	    apt-get install -y -qq $$missing >/dev/null 2>&1 || \
	      { apt-get update -qq >/dev/null && apt-get install -y -qq $$missing >/dev/null; }; \
	  else echo "make test needs these system packages: install them (Debian/Ubuntu: sudo apt-get install$$missing)"; exit 1; fi; \
	fi

test: $(STAMP) system-deps
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(MAKE) --no-print-directory typecheck
	$(NUMPY_SIMD) timeout --signal=USR1 --kill-after=60 $(TEST_TIMEOUT_S) $(BIN)/python -m pytest

# mypy reads the package through a link named scoopcell to the repository (the editable
# install's import hook is invisible to it): strict on planners, vision, devices (pyproject.toml).
typecheck: $(STAMP)
	@d=$$(mktemp -d) && ln -s "$(CURDIR)" "$$d/scoopcell" && \
	MYPYPATH="$$d" $(BIN)/mypy --cache-dir .cache/mypy $(addprefix -p scoopcell.,$(ROOMS)); \
	rc=$$?; rm -rf "$$d"; exit $$rc

bench: $(STAMP)
	$(BIN)/python benchmarks/sim_motion.py

clean:
	rm -rf $(VENV) runs .pytest_cache .ruff_cache
