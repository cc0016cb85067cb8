# Two commands (README): `make demo` runs the main job, `make test` runs the tests.
# Both bootstrap a virtual environment in .venv on first use.

PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed

.PHONY: demo test test-numpy lint bench models

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -c constraints.txt -e '.[dev,notebooks,dask,envs]'
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/pj compare --scenario three-havs --params physical --out out/three-havs

test: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/pytest

# The same tests on the numpy reference alone (no compiled kernels; pj_kernels).
test-numpy: $(STAMP)
	PJ_KERNELS=numpy $(VENV)/bin/pytest

lint: $(STAMP)
	$(VENV)/bin/ruff check .

bench: $(STAMP)
	$(VENV)/bin/python benchmarks/bench_twin.py
