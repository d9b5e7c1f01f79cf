# tendrilsim: two commands do everything on a fresh machine.
#   make main   -> set up .venv and run the paper's case 1 (result, figures and viewer in results/case1)
#   make test   -> set up .venv and run the whole test suite
# `make check` adds ruff and mypy (what .ci/run calls); `make docs` builds the API reference.

PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export MPLBACKEND := Agg

.PHONY: main test lint typecheck check docs bench gallery clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	touch $(STAMP)

main: $(STAMP)
	$(VENV)/bin/tendrilsim run examples/paper_case1.toml -o results/case1 --render
	$(VENV)/bin/tendrilsim view results/case1 -o results/case1/viewer.html

test: $(STAMP)
	$(PY) -m pytest -q -n 2

lint: $(STAMP)
	$(PY) -m ruff check src tests benchmarks examples scripts validation
	$(PY) -m ruff format --check src tests benchmarks examples scripts validation

typecheck: $(STAMP)
	$(PY) -m mypy

check: test lint typecheck

# the API reference from the numpydoc docstrings (build/docs/index.html); a reference to a name
# that does not exist (renamed, removed, misspelt) fails the build
docs: $(STAMP)
	rm -rf docs/api/generated
	$(PY) -m sphinx -q -n -W --keep-going -b html docs/api build/docs

gallery: $(STAMP)
	$(PY) scripts/make_gallery.py

bench: $(STAMP)
	$(PY) benchmarks/bench_inner_step.py
	$(PY) benchmarks/bench_simulator.py
	$(PY) benchmarks/bench_large_n.py
	$(PY) benchmarks/bench_cli.py
	$(PY) benchmarks/bench_animation.py
	$(PY) benchmarks/bench_shape_dispatch.py
	$(PY) benchmarks/bench_robot.py
	$(PY) benchmarks/bench_sweep.py

clean:
	rm -rf $(VENV) results
