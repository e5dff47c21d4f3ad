# Two commands, both idempotent on a fresh Debian machine (as root): `make demo` and `make test`.
# Each installs only what is missing: Debian packages, the Python venv, the pinned three.js.

SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.watergraph-installed
NODE_STAMP := node_modules/.watergraph-installed

# The suite runs on WORKERS processes (pytest-xdist; auto: one per core). Tests that share a module
# fixture stay on one worker (--dist loadgroup, groups set in tests/markers.py); each worker keeps
# its own Chromium. `make test WORKERS=1` runs them one after another.
WORKERS ?= auto
PYTEST := $(PY) -m pytest -n $(WORKERS) --dist loadgroup --durations=15

.PHONY: demo test check docs setup system lint typecheck clean

test: setup
	$(VENV)/bin/ruff check .
	$(MAKE) --no-print-directory typecheck
	$(PYTEST)

# Everything but the browser tests (no Chromium): the quick loop while editing; CI runs `make test`.
check: setup
	$(VENV)/bin/ruff check .
	$(MAKE) --no-print-directory typecheck
	$(PYTEST) -m "not browser"

demo: setup
	$(PY) -m watergraph demo --out build/demo

setup: system $(STAMP) $(NODE_STAMP)

# Debian packages: apt runs only when a needed command or driver is missing.
system:
	@missing=""; \
	command -v chromium >/dev/null || missing="$$missing chromium"; \
	command -v glslangValidator >/dev/null || missing="$$missing glslang-tools"; \
	command -v spirv-opt >/dev/null || missing="$$missing spirv-tools"; \
	command -v node >/dev/null || missing="$$missing nodejs"; \
	command -v npm >/dev/null || missing="$$missing npm"; \
	ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1 || missing="$$missing mesa-vulkan-drivers libvulkan1"; \
	ls /usr/lib/*/libEGL_mesa.so.0 >/dev/null 2>&1 || missing="$$missing libegl1 libegl-mesa0 libgl1-mesa-dri"; \
	command -v pgrep >/dev/null || missing="$$missing procps"; \
	$(PYTHON) -c "import ensurepip, venv" 2>/dev/null || missing="$$missing python3-venv"; \
	if [ -n "$$missing" ]; then \
		echo "installing Debian packages:$$missing"; \
		export DEBIAN_FRONTEND=noninteractive; \
		apt-get update -q && apt-get install -y -q --no-install-recommends $$missing; \
	fi

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[test,render,watch,docs]'
	@touch $@

$(NODE_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund
	@touch $@

docs: setup
	$(PY) docs/build.py --out build/docs

lint: setup
	$(VENV)/bin/ruff check .

# mypy cannot follow pyproject's package-dir (backends/ is installed as watergraph.backends), so the
# installed layout is rebuilt here as links and mypy checks that tree ([tool.mypy] in pyproject.toml);
# sed prints each error at its file in this repository.
TYPECHECK_TREE := build/typecheck/watergraph
typecheck: setup
	@rm -rf $(TYPECHECK_TREE) && mkdir -p $(TYPECHECK_TREE)
	@for entry in watergraph/*; do ln -s ../../../$$entry $(TYPECHECK_TREE)/; done
	@for folder in backends nodes examples; do ln -s ../../../$$folder $(TYPECHECK_TREE)/$$folder; done
	@set -o pipefail; $(VENV)/bin/mypy | sed -E 's#^$(TYPECHECK_TREE)/(backends|nodes|examples)/#\1/#; s#^build/typecheck/##'

clean:
	rm -rf build .pytest_cache
